// Controller D (gait_follower): it follows a gait of `wormtune gait` as its replay does where
// the gait was computed, lands its anchors at the contact length a changed pipe has, is
// deterministic, and its config is validated (a bad gait or gain names its key).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iomanip>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "io/results.h"
#include "optim/gait/gait_job.h"
#include "optim/run/runner.h"
#include "optim/tune/tune.h"
#include "optim/tune/tune_job.h"
#include "scratch_files.h"
#include "wormtune/config_yaml.h"
#include "wormtune/gait_follower.h"
#include "wormtune/gait_table.h"
#include "wormtune/metrics.h"
#include "wormtune/model.h"
#include "wormtune/playback_table.h"
#include "wormtune/simulate.h"

namespace wormtune {
namespace {

namespace fs = std::filesystem;

const fs::path kGait = fs::path(WORMTUNE_SOURCE_DIR) / "results/gait/paper_095Hz";
// D's shipped reference (configs/gait/paper_095Hz_follower.yaml).
const fs::path kFollowerGait = fs::path(WORMTUNE_SOURCE_DIR) / "results/gait/paper_095Hz_follower";

// The committed paper gait at 0.95 Hz (or the one in `gait`) followed by D for `periods` of
// it, `extra` YAML appended and `keys` added to controller.gait_follower.
Config follower(const std::string& extra, int periods, const std::string& keys = "", const fs::path& gait = kGait) {
  std::ostringstream yaml;
  yaml << "controller:\n  type: gait_follower\n  gait_follower: {file: " << (gait / "gait.csv").string() << keys
       << "}\n"
       << "sim: {duration_s: " << periods * 1.0526315789473684 << ", stop_at_pipe_end: false}\n"
       << "output: {every_s: 0.01}\n" << extra;
  return parse_config(yaml.str(), "follower.yaml");
}

struct Measured {
  double speed_mps, slip_per_m_J;
};

Measured measure(const wormtune::Run& run) {
  EXPECT_EQ(run.status, RunStatus::ok) << run.reason;
  const double distance = run.ticks.com.back() - run.ticks.com.front();
  return {distance / (run.ticks.t.back() - run.ticks.t.front()), run.ledger.slip_loss_J / distance};
}

// A step of the radius from 38 to 30 mm, a 0.3 m ramp ahead of the body (the slope 0.027,
// well inside the friction cone).
const std::string kStep = "pipe: {length_m: 1.0e+6, table: [[0, 0.038], [0.70, 0.038], [1.0, 0.030], [100, 0.030]]}\n";

// The keys' defaults before the shipped settings became the defaults (0.10.0; docs/follower.md,
// "Shipped settings").
const std::string kOldDefaults =
    ", max_rate_scale: 1, search_speed_mps: 0.15, length_gain_N_per_m: 500, rate_gain_N_s_per_m: 10, steep_slope: 0.3";

// Where the gait was computed (the straight 38 mm pipe), D is its replay with feedback
// that has nothing to correct: the speed within 1%, the slip within 0.01 J/m; so it was with
// 0.10.0's defaults, and so it is with today's, whose faster clock is for strides that
// shrink, not this one.
TEST(GaitFollower, StraightPipeKeepsTheReplaysSpeedAndSlip) {
  Config replay = load_config(kGait / "replay/config.resolved.yaml");
  const Measured open_loop = measure(simulate(replay));
  for (const std::string keys : {"", kOldDefaults.c_str()}) {
    const Measured closed = measure(simulate(follower("pipe: {length_m: 1.0e+6}\n", 5, keys)));
    EXPECT_NEAR(closed.speed_mps, open_loop.speed_mps, 0.01 * open_loop.speed_mps) << keys;
    EXPECT_NEAR(closed.slip_per_m_J, open_loop.slip_per_m_J, 0.01) << keys;
  }
  EXPECT_GT(open_loop.speed_mps, 0.165);  // the gait's 171 mm/s, so the comparison means something
}

// Past a step to 30 mm the stride shrinks to 4 (70 - 52.9) mm = 68 mm; there the clock runs
// up to max_rate_scale = 1.1 times faster (the default; the swing's share, 0.38, would allow
// 2.6), and the body a little more (measured 82 against 69 mm/s at max_rate_scale 1, 1.18;
// 0.11.0's default 1.2 gave 86 with its gains), over the last four periods, the whole body
// in the 30 mm pipe. The clock itself (its phase in the controller trace) runs 1.10 times as
// fast, less what it waits for late touch-downs.
TEST(GaitFollower, ClockRunsFasterWhereTheStrideShrinks) {
  struct Late {
    double speed_mps, phase_per_s;
  };
  const auto late = [](const std::string& keys) {
    const wormtune::Run run = simulate(follower(kStep, 14, keys));
    EXPECT_EQ(run.status, RunStatus::ok) << run.reason;
    EXPECT_GT(run.series.back().x.front(), 1.0) << "the tail must have passed the step";
    const auto& t = run.ticks.t;
    const auto from = static_cast<std::size_t>(std::lower_bound(t.begin(), t.end(), t.back() - 4.2) - t.begin());
    double turned = 0;  // the phase's advance, unwrapped
    for (std::size_t k = from + 1; k < run.controller_trace.size(); ++k) {
      const double step = run.controller_trace[k][0] - run.controller_trace[k - 1][0];
      turned += step < -0.5 ? step + 1 : step;
    }
    const double span = run.ticks.t[run.controller_trace.size() - 1] - t[from];
    return Late{(run.ticks.com.back() - run.ticks.com[from]) / (t.back() - t[from]), turned / span};
  };
  const Late faster = late(""), nominal = late(", max_rate_scale: 1.0");
  EXPECT_NEAR(faster.speed_mps / nominal.speed_mps, 1.18, 0.04);  // measured 1.176
  EXPECT_GT(faster.phase_per_s / nominal.phase_per_s, 1.05);
  EXPECT_LE(faster.phase_per_s / nominal.phase_per_s, 1.1 + 1e-9);
}

// The feedback does the work where the gait is off: on a body softer than the one it was
// computed for (K = 11 N, not 13) the replayed forces overstretch it and its anchors slip
// (2.5 J/m measured); D's length and rate feedback holds it near the gait (0.1 J/m), and
// without that feedback D slips like the replay.
TEST(GaitFollower, FeedbackKeepsASofterBodyFromSlipping) {
  const std::string softer = "body: {spring_K_N: 11}\npipe: {length_m: 1.0e+6}\n";
  const Measured closed = measure(simulate(follower(softer, 5)));
  const Measured open =
      measure(simulate(follower(softer, 5, ", length_gain_N_per_m: 0, rate_gain_N_s_per_m: 0")));
  EXPECT_LT(closed.slip_per_m_J, 0.2);
  EXPECT_GT(open.slip_per_m_J, 1.0);
}

// D past kStep.
Config radius_step(const std::string& keys = "") {
  return follower(kStep, 14, keys);
}

// Ticks D and, after each tick, asks it what it estimates.
struct Probe : Controller {
  GaitFollower& d;
  std::function<void(const ControlInput&)> look;
  Probe(GaitFollower& follower, std::function<void(const ControlInput&)> f) : d(follower), look(std::move(f)) {}
  void tick(const ControlInput& in, std::span<double> force_N) override {
    d.tick(in, force_N);
    look(in);
  }
};

// Runs D itself, to ask it during the run (look, after each tick) or afterwards what it sensed.
wormtune::Run run_follower(const Config& c, GaitFollower& d,
                           std::function<void(const ControlInput&)> look = [](const ControlInput&) {}) {
  PlaybackConfig p;
  p.start = gait_follower_start(c);
  const BodyState start = playback_start_state(p);
  SimulateOptions options;
  options.initial_state = &start;
  Probe probe(d, std::move(look));
  return simulate(Model(c), c, probe, options);
}

// Once the whole body has passed the step, every anchor has landed at the new contact
// length 2 sqrt(l0^2 - r^2) = 52.9 mm, sensed at touch-down, not at the gait's 25 mm.
TEST(GaitFollower, AnchorsLandAtTheContactLengthOfANarrowerPipe) {
  const Config c = radius_step();
  GaitFollower d(c);
  const wormtune::Run run = run_follower(c, d);
  ASSERT_EQ(run.status, RunStatus::ok) << run.reason;
  ASSERT_GT(run.series.back().x.front(), 1.0) << "the tail must have passed the step";
  const double lc = 2 * std::sqrt(0.04 * 0.04 - 0.030 * 0.030);
  for (int k = 0; k < c.body.segments; ++k) EXPECT_NEAR(d.contact_length(k), lc, 1e-3) << "segment " << k + 1;
}

// The goal (docs/follower.md, "What limits it"): the step costs no more slip than each
// segment crossing it once with its anchor sliding by half the change of the contact length
// under the largest per-wall normal force D's forces allow (|F| <= 80 N):
// 12 x 2 walls x mu_k 80 N x (52.9 - 25.0) mm / 2 = 2.7 J.
double derived_step_bound_J(const Config& c) {
  const double lc = 2 * std::sqrt(0.04 * 0.04 - 0.030 * 0.030);
  return c.body.segments * 2 * c.friction.mu_kinetic * 80.0 * (lc - 0.02498) / 2;
}

// D following its shipped reference, the gait of wide margins (configs/gait/
// paper_095Hz_follower.yaml), meets the derived bound: 1.6 J measured. Following the paper
// gait it does not (2.8 J, within 4% of the bound, so not asserted; with 0.10.0's defaults
// 7.1 J, most of it in the uniform 30 mm pipe after the step, where the two waves' anchors
// stay about 14 mm out of the gait's spacing): the reference's margins meet the bound.
TEST(GaitFollower, RadiusStepSlipsLessThanTheDerivedBound) {
  const Config c = follower(kStep, 14, "", kFollowerGait);
  const wormtune::Run run = simulate(c);
  ASSERT_EQ(run.status, RunStatus::ok) << run.reason;
  ASSERT_GT(run.series.back().x.front(), 1.0) << "the tail must have passed the step";
  EXPECT_LT(run.ledger.slip_loss_J, derived_step_bound_J(c));
}

// kStep's ramp: r falls by 8 mm over 0.3 m toward the head.
constexpr double kRampFrom = 0.70, kRampTo = 1.0, kRampSlope = -0.008 / 0.3;
double step_radius(double x) { return 0.038 + kRampSlope * std::clamp(x - kRampFrom, 0.0, kRampTo - kRampFrom); }

// The head has no anterior neighbour to take the wall's slope from; it takes it from its own
// touch-downs a cycle apart. Without that it saw every wall as level and pressed on a
// converging wall as steep as the friction cone, whose axial push N r' then sent both its
// anchor and the one behind sliding back (dev pipe p09: 1.23 J/m; with it 0.89). On the
// ramp its estimate lies between the ramp's slope and 0 (a secant of r(x)) and is steep
// (beyond steep_slope x mu_static_estimate, 0.1 x 0.12) while the head crosses it.
TEST(GaitFollower, TheHeadTakesTheWallsSlopeFromItsOwnTouchDowns) {
  const Config c = radius_step("");
  GaitFollower d(c);
  const int head = c.body.segments - 1;
  double steepest = 0;
  const wormtune::Run run =
      run_follower(c, d, [&](const ControlInput&) { steepest = std::min(steepest, d.wall_slope(head)); });
  ASSERT_EQ(run.status, RunStatus::ok) << run.reason;
  EXPECT_LT(steepest, -0.1 * 0.12);
  EXPECT_GT(steepest, 1.1 * kRampSlope);
}

// The head's estimate at work, in development pipe p09 (docs/follower.md: a 216 mm
// narrowing to 29.9 mm, its converging half as steep as 0.12), run as the development plan
// runs it: D slipped 1.23 J/m while its head pressed on that wall, 0.89 with the estimate
// alone, 0.93 with the landing prediction below as well; this guards that.
TEST(GaitFollower, AHeadOnASteepConvergingWallNoLongerPushesTheBodyBack) {
  std::ostringstream yaml;
  yaml << "controller:\n  type: gait_follower\n  gait_follower: {file: " << (kGait / "gait.csv").string()
       << "}\nsim: {duration_s: 14.0, dt_max_s: 0.001, control_dt_s: 0.001}\noutput: {every_s: 0.01}\nseed: 7\n"
       << "pipe: {preset: straight, narrowings: [{start_m: 0.666, length_m: 0.216, min_radius_m: 0.0299}]}\n";
  const wormtune::Run run = simulate(parse_config(yaml.str(), "p09.yaml"));
  ASSERT_EQ(run.status, RunStatus::ok) << run.reason;
  EXPECT_LT(run.ledger.slip_loss_J / (run.ticks.com.back() - run.ticks.com.front()), 1.08);
}

// A segment coming down to the wall expects it where the wall through its two anterior
// neighbours' touch-downs is at its own place (on the ramp: the contact length of r there,
// 2 sqrt(l0^2 - r^2)), not one neighbour further along. Measured: 0.24 mm off on average
// while the three are on the ramp, where the neighbour's own contact length is 4.5 mm off
// and the former rule (that length less the change between the two neighbours)
// 1.1 mm.
TEST(GaitFollower, ALandingIsPredictedWhereTheSegmentIs) {
  const Config c = radius_step("");
  GaitFollower d(c);
  const double l0 = c.body.link_length_m;
  double error = 0, neighbour_error = 0;
  int ticks = 0;
  const wormtune::Run run = run_follower(c, d, [&](const ControlInput& in) {
    for (int k = 0; k + 2 < c.body.segments; ++k) {
      const auto i = static_cast<std::size_t>(k);
      const auto mid = [&](std::size_t j) { return 0.5 * (in.x[j] + in.x[j + 1]); };
      const bool on_ramp = mid(i) > kRampFrom + 0.02 && mid(i + 2) < kRampTo - 0.02;
      if (!on_ramp || d.mode(k) != GaitFollower::Mode::free || d.mode(k + 1) != GaitFollower::Mode::anchored) continue;
      const double r = step_radius(mid(i));
      const double truth = 2 * std::sqrt(l0 * l0 - r * r);
      error += std::abs(d.predicted_contact(k, in.x) - truth);
      neighbour_error += std::abs(d.contact_length(k + 1) - truth);
      ++ticks;
    }
  });
  ASSERT_EQ(run.status, RunStatus::ok) << run.reason;
  ASSERT_GT(ticks, 100);
  EXPECT_LT(error / ticks, 0.5e-3) << "the neighbour's own contact length is " << neighbour_error / ticks << " m off";
}

// D's reference gait, configs/gait/paper_095Hz_follower.yaml (docs/follower.md, "The
// reference gait's margins"): anchors that use at most 40% of mu_s N and press with at least
// 10 N cost no speed at 0.95 Hz, where the stride bound sets it, and D following that gait
// keeps the replay's straight-pipe speed and slip as it does with the paper gait. In two
// development pipes (p06, a 169 mm narrowing to 29.8 mm, and p08, a 290 mm widening to
// 40.2 mm, run as the development plan runs them) D slipped 0.38 and 0.21 J/m with it,
// against 0.91 and 0.54 with the paper gait: 0.41 of the sum (0.11.0's defaults: 0.42); this
// guards half of the gain (RadiusStepSlipsLessThanTheDerivedBound checks the committed gait
// over the radius step).
TEST(GaitFollower, AGaitWithWideMarginsIsAsFastAndSlipsLessWhereThePipeChanges) {
  const fs::path dir = testing_support::scratch_dir("gait_follower");
  // The kinematic start alone finds the job's gait (its other starts tie with it).
  const GaitJob job = load_gait_job(fs::path(WORMTUNE_SOURCE_DIR) / "configs/gait/paper_095Hz_follower.yaml",
                                    {"starts={perturbed: 0, controller_A: false}", "replay={periods: 5}"});
  const GaitOutcome outcome = run_gait_job(job, dir, [](const std::string&) {});
  ASSERT_TRUE(outcome.solved && outcome.replayed);
  const auto speed = [](const fs::path& gait) {
    return nlohmann::json::parse(testing_support::read_file(gait / "gait.json")).at("speed_mps").get<double>();
  };
  EXPECT_NEAR(speed(dir), speed(kGait), 1e-6 * speed(kGait));

  const Measured open_loop = measure(simulate(load_config(dir / "replay/config.resolved.yaml")));
  const auto run = [&](const fs::path& gait, const std::string& pipe, double duration_s) {
    std::ostringstream yaml;
    yaml << "controller:\n  type: gait_follower\n  gait_follower: {file: " << (gait / "gait.csv").string()
         << "}\nsim: {duration_s: " << duration_s << ", dt_max_s: 0.001, control_dt_s: 0.001}\n"
         << "output: {every_s: 0.01}\nseed: 7\npipe: " << pipe << "\n";
    return measure(simulate(parse_config(yaml.str(), "follower.yaml")));
  };
  const Measured straight = run(dir, "{length_m: 1.0e+6}", 5 * 1.0526315789473684);
  EXPECT_NEAR(straight.speed_mps, open_loop.speed_mps, 0.01 * open_loop.speed_mps);
  EXPECT_NEAR(straight.slip_per_m_J, open_loop.slip_per_m_J, 0.01);

  double paper = 0, margins = 0;
  for (const std::string pipe : {"{preset: straight, narrowings: [{start_m: 0.711, length_m: 0.169, min_radius_m: 0.0298}]}",
                                 "{preset: straight, narrowings: [{start_m: 0.74, length_m: 0.29, min_radius_m: 0.0402}]}"}) {
    paper += run(kGait, pipe, 14.0).slip_per_m_J;
    margins += run(dir, pipe, 14.0).slip_per_m_J;
  }
  EXPECT_LT(margins, 0.70 * paper) << "paper gait " << paper << " J/m, margins " << margins << " J/m";
}

// The phase coupling: a segment past its predicted contact length with no wall holds the
// clock (at most max_wait_s), and while the clock is held no anchor lifts off, since the
// handover cannot happen before the new anchor has landed. In development pipe p08 (a 290 mm
// widening to 40.2 mm, where the wall is further out than the anterior neighbours predict)
// the clock is held for 0.37 s of the run's 12.6 s; with max_wait_s 0 the segments give up
// at once and it is held for 4 ms (a tick a search).
TEST(GaitFollower, ALateTouchDownHoldsTheClockAndTheAnchors) {
  const auto held_s = [](const std::string& keys) {
    const Config c = follower("pipe: {preset: straight, narrowings: [{start_m: 0.74, length_m: 0.29, min_radius_m: 0.0402}]}\n",
                              12, keys, kFollowerGait);
    GaitFollower d(c);
    double previous = -1, held = 0;
    std::vector<GaitFollower::Mode> before(static_cast<std::size_t>(c.body.segments), GaitFollower::Mode::free);
    int lift_offs_while_held = 0, held_without_search = 0;
    const wormtune::Run run = run_follower(c, d, [&](const ControlInput& in) {
      const bool still = d.phase() == previous;
      bool searching = false;
      for (int k = 0; k < c.body.segments; ++k) {
        const auto i = static_cast<std::size_t>(k);
        searching = searching || d.mode(k) == GaitFollower::Mode::searching;
        if (still && before[i] == GaitFollower::Mode::anchored && d.mode(k) == GaitFollower::Mode::free) ++lift_offs_while_held;
        before[i] = d.mode(k);
      }
      if (still) {
        held += in.dt;
        held_without_search += searching ? 0 : 1;
      }
      previous = d.phase();
    });
    EXPECT_EQ(run.status, RunStatus::ok) << run.reason;
    EXPECT_EQ(lift_offs_while_held, 0) << keys;
    EXPECT_EQ(held_without_search, 0) << keys;
    return held;
  };
  const double waiting = held_s(""), not_waiting = held_s(", max_wait_s: 0");
  EXPECT_GT(waiting, 0.2);
  EXPECT_LT(not_waiting, 0.02);
}

// The anchors' normal-force target: an anchor presses so that the gait's traction uses at
// most friction_margin of mu_static_estimate N. D's reference gait uses up to 0.405 of
// mu_s N (0.38 in 95% of the sticking samples in the straight pipe, 28 N on average). With
// friction_margin 0.15 its anchors press with 39 N on average, 1.4 times the open loop's
// (neither more nor much less than the traction needs), and 95% of them use at most 0.22,
// above the 0.15 aimed at: an anchor's pressure starts from the gait's at its touch-down and
// the loop takes a few tens of ms to raise it; with the loop
// off (normal_gain_per_s 0), 28 N and 0.38 again. The force bound is lowered to -400 N for
// this: at D's -80 N (the gait's own) the anchors hit it in 30% of the samples and press
// with 30 N.
TEST(GaitFollower, AnchorsPressForTheGaitsTractionWithTheMargin) {
  struct Pressing {
    double mean_N, use_p95;
  };
  const auto pressing = [](const std::string& keys) {
    std::ostringstream yaml;
    yaml << "controller:\n  type: gait_follower\n  limits: {min_N: -400}\n  gait_follower: {file: "
         << (kFollowerGait / "gait.csv").string() << ", friction_margin: 0.15" << keys
         << "}\nsim: {duration_s: " << 5 * 1.0526315789473684 << "}\noutput: {every_s: 0.01}\npipe: {length_m: 1.0e+6}\n";
    const Config c = parse_config(yaml.str(), "follower.yaml");
    const wormtune::Run run = simulate(c);
    EXPECT_EQ(run.status, RunStatus::ok) << run.reason;
    std::vector<double> use;
    double sum_N = 0;
    for (const Sample& s : run.series) {
      for (std::size_t i = 0; s.t >= 2.0 && i < s.state.size(); ++i) {
        if (s.state[i] != ContactState::stick || s.normal[i] < 1.0) continue;
        use.push_back(std::abs(s.tangential[i]) / (c.friction.mu_static * s.normal[i]));
        sum_N += s.normal[i];
      }
    }
    EXPECT_GT(use.size(), 500u);
    std::sort(use.begin(), use.end());
    return Pressing{sum_N / static_cast<double>(use.size()), use[use.size() * 95 / 100]};
  };
  const Pressing loop = pressing(""), open = pressing(", normal_gain_per_s: 0");
  EXPECT_LT(loop.use_p95, 0.25);
  EXPECT_GT(open.use_p95, 0.35);
  EXPECT_GT(loop.mean_N, 1.3 * open.mean_N);
  EXPECT_LT(loop.mean_N, 1.8 * open.mean_N) << "pressing harder than the traction needs";
}

// D's resolved config holds the sections D reads (its own, the force limits, the ramp of
// the metrics' window) and none of the other controllers' defaults.
TEST(GaitFollower, AResolvedConfigHoldsWhatDReads) {
  const std::string yaml = to_yaml(follower("", 1));
  for (const char* kept : {"\n  gait_follower:\n", "\n  limits:\n", "\n  sine:\n    ramp_s: "}) {
    EXPECT_NE(yaml.find(kept), std::string::npos) << kept << " in\n" << yaml;
  }
  for (const char* left_out : {"\n  shc:", "\n  anchor:", "\n  progress:", "\n  feedback:", "\n  playback:", "amplitude_N"}) {
    EXPECT_EQ(yaml.find(left_out), std::string::npos) << left_out << " in\n" << yaml;
  }
}

// The same config gives the same run, bit for bit, on one thread or on four at once.
TEST(GaitFollower, DeterministicAtAnyThreadCount) {
  const Config c = follower("pipe: {preset: paper_narrowing}\n", 3);
  const wormtune::Run one = simulate(c);
  std::vector<wormtune::Run> runs(4);
  std::vector<std::thread> threads;
  for (wormtune::Run& r : runs) threads.emplace_back([&c, &r] { r = simulate(c); });
  for (std::thread& t : threads) t.join();
  for (const wormtune::Run& r : runs) {
    EXPECT_EQ(r.ticks.com, one.ticks.com);
    EXPECT_EQ(r.ticks.force, one.ticks.force);
    EXPECT_EQ(r.controller_trace, one.controller_trace);
  }
}

std::string error_of(const std::string& yaml) {
  try {
    parse_config(yaml, "bad.yaml");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

std::string with_gait(const std::string& file, const std::string& more = "") {
  return "controller:\n  type: gait_follower\n  gait_follower: {file: " + file + more + "}\n";
}

TEST(GaitFollower, ConfigErrorsNameTheirKey) {
  const std::string gait = (kGait / "gait.csv").string();
  EXPECT_TRUE(error_of(with_gait(gait)).empty());
  EXPECT_TRUE(error_of(with_gait((kGait / "gait.json").string())).empty());
  // Another segment count.

  EXPECT_NE(error_of("body: {segments: 6}\n" + with_gait(gait)).find("controller.gait_follower.file: is a gait of 12 "
                                                                      "segments, but body.segments = 6"),
            std::string::npos);
  // Missing.
  EXPECT_NE(error_of(with_gait("/nonexistent/gait.csv")).find("controller.gait_follower.file: cannot read"),
            std::string::npos);
  EXPECT_NE(error_of("controller: {type: gait_follower}\n").find("controller.gait_follower.file: must name a gait"),
            std::string::npos);
  // Not periodic: a period less its last 100 of 1053 rows.
  const fs::path broken = fs::path(testing::TempDir()) / "gait_not_periodic.csv";
  {
    std::ifstream in(gait);
    std::ofstream out(broken);
    std::vector<std::string> lines;
    for (std::string line; std::getline(in, line);) lines.push_back(line);
    for (std::size_t r = 0; r + 100 < lines.size(); ++r) out << lines[r] << "\n";
  }
  EXPECT_NE(error_of(with_gait(broken.string())).find("controller.gait_follower.file: is not periodic"),
            std::string::npos)
      << error_of(with_gait(broken.string()));
  // Bad gains and thresholds, each named.
  for (const std::string key : {"length_gain_N_per_m: -1", "rate_gain_N_s_per_m: -1", "normal_gain_per_s: 2000",
                                "friction_margin: 0", "friction_margin: 1.5", "touch_normal_N: 0",
                                "mu_static_estimate: 0", "steep_slope: -1", "max_rate_scale: 0.5", "search_floor_m: 0.09"}) {
    const std::string name = key.substr(0, key.find(':'));
    EXPECT_NE(error_of(with_gait(gait, ", " + key)).find("controller.gait_follower." + name), std::string::npos) << key;
  }
  // A gait file is read only for controller D.
  EXPECT_NE(error_of("controller:\n  type: sine\n  gait_follower: {file: " + gait + "}\n")
                .find("is read by controller.type gait_follower only"),
            std::string::npos);
}

// A copy of the paper gait, or one with F1_N of its second row 0.1 N larger (still a valid,
// periodic gait).
void write_gait(const fs::path& path, bool changed) {
  std::string text = testing_support::read_file(kGait / "gait.csv");
  if (changed) {
    std::size_t at = text.find('\n', text.find('\n') + 1) + 1;  // the second data row
    for (int column = 0; column < 1 + 12 + 13; ++column) at = text.find(',', at) + 1;  // t, l, x
    const std::size_t end = text.find(',', at);
    std::ostringstream F;
    F << std::setprecision(17) << std::stod(text.substr(at, end - at)) + 0.1;
    text.replace(at, end - at, F.str());
  }
  std::ofstream(path, std::ios::binary) << text;
}

// A D run keeps its gait beside its config.resolved.yaml and names that copy: the directory,
// moved, reruns bit for bit; a resume compares what the gait holds, not its path (from any
// current directory an unchanged gait skips the run, a changed one at the same path runs
// it again and replaces the copy).
TEST(GaitFollower, ARunKeepsItsGaitAndAResumeComparesWhatItHolds) {
  const fs::path dir = testing_support::scratch_dir("gait_follower");
  write_gait(dir / "gait.csv", false);
  std::ofstream(dir / "config.yaml") << "controller: {type: gait_follower, gait_follower: {file: gait.csv}}\n"
                                        "sim: {duration_s: 0.5}\n";
  const auto run_once = [&] {
    Config c = load_config(dir / "config.yaml");
    c.output.dir = (dir / "run").string();
    return run_all({RunSpec{.name = "run", .title = "run", .config = c}}, RunnerOptions{}).front();
  };
  ASSERT_FALSE(run_once().skipped);
  const std::string resolved = testing_support::read_file(dir / "run" / "config.resolved.yaml");
  EXPECT_NE(resolved.find("file: gait.csv"), std::string::npos) << resolved;
  EXPECT_EQ(load_config(dir / "run" / "config.resolved.yaml").controller.gait_follower.gait,
            load_config(dir / "config.yaml").controller.gait_follower.gait);
  const fs::path cwd = fs::current_path();
  fs::current_path(testing_support::scratch_dir("gait_follower_cwd"));
  EXPECT_TRUE(run_once().skipped);
  fs::current_path(cwd);
  // Moved, the directory reruns from its own copy.
  const std::string series = testing_support::read_file(dir / "run" / "series.csv");
  fs::rename(dir / "run", dir / "moved");
  EXPECT_EQ(series_csv(simulate(load_config(dir / "moved" / "config.resolved.yaml"))), series);
  fs::rename(dir / "moved", dir / "run");
  write_gait(dir / "gait.csv", true);
  EXPECT_FALSE(run_once().skipped);  // another gait at the same path is another run
  EXPECT_EQ(load_config(dir / "run" / "config.resolved.yaml").controller.gait_follower.gait,
            load_config(dir / "config.yaml").controller.gait_follower.gait);
  EXPECT_NE(testing_support::read_file(dir / "run" / "series.csv"), series);
}

// A tune job's job.json holds its base gait's checksum: a changed gait at the same path
// refuses to resume the evaluations of the old one, naming the key.
TEST(GaitFollower, ATuneJobRefusesToResumeWithAChangedGait) {
  const fs::path dir = testing_support::scratch_dir("gait_follower_tune");
  write_gait(dir / "gait.csv", false);
  std::ofstream(dir / "job.yaml") << "base: {sim: {duration_s: 0.2}, controller: {type: gait_follower, "
                                     "gait_follower: {file: gait.csv}}}\n"
                                     "parameters: [{key: controller.gait_follower.length_gain_N_per_m, lower: 20, "
                                     "upper: 900}]\n"
                                     "scenarios: [{name: straight}]\n"
                                     "objective: speed\nalgorithm: {name: GN_DIRECT_L}\nstop: {evaluations: 1}\n"
                                     "robustness: {scenarios: [], finer_step: false}\n";
  const auto run = [&] {
    return tune(load_tune_job(dir / "job.yaml"), {.out = dir / "out", .jobs = 1, .stop = nullptr, .progress = {}, .note = {}});
  };
  run();
  EXPECT_NO_THROW(run());  // the same gait resumes
  write_gait(dir / "gait.csv", true);
  try {
    run();
    ADD_FAILURE() << "resumed the evaluations of another gait";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("changed: base.controller.gait_follower.file_checksum"), std::string::npos)
        << e.what();
  }
}

// A tune directory keeps its base gait as a run directory does: best_config.yaml,
// best_plan.yaml and job.json name the copy beside them, not the gait's path in the
// checkout, so the directory runs, and its job resumes, from another checkout.
TEST(GaitFollower, ATuneDirectoryKeepsItsGaitAndNamesNoPathOfTheCheckout) {
  const fs::path root = testing_support::scratch_dir("gait_follower_tune_moved");
  const fs::path checkout = root / "checkout";
  fs::create_directories(checkout / "gaits");
  write_gait(checkout / "gaits" / "gait.csv", false);
  std::ofstream(checkout / "job.yaml")
      << "base: {sim: {duration_s: 0.2}, controller: {type: gait_follower, gait_follower: {file: gaits/gait.csv}}}\n"
         "parameters: [{key: controller.gait_follower.length_gain_N_per_m, lower: 20, upper: 900}]\n"
         "scenarios: [{name: straight}]\n"
         "objective: speed\nalgorithm: {name: GN_DIRECT_L}\nstop: {evaluations: 1}\n"
         "robustness: {scenarios: [], finer_step: false}\n";
  const auto run = [](const fs::path& from) {
    tune(load_tune_job(from / "job.yaml"), {.out = from / "out", .jobs = 1, .stop = nullptr, .progress = {}, .note = {}});
  };
  run(checkout);
  const Config base = load_config(checkout / "out" / "best_config.yaml");  // reads out/gait.csv
  for (const char* name : {"best_config.yaml", "best_plan.yaml", "job.json", "tune.json"}) {
    const std::string text = testing_support::read_file(checkout / "out" / name);
    EXPECT_EQ(text.find("gaits"), std::string::npos) << name << " names the checkout's gait";
    EXPECT_NE(text.find("file: gait.csv"), std::string::npos) << name;
  }
  fs::rename(checkout, root / "elsewhere");
  const fs::path moved = root / "elsewhere";
  EXPECT_EQ(load_config(moved / "out" / "best_config.yaml").controller.gait_follower.gait,
            base.controller.gait_follower.gait);
  EXPECT_NO_THROW(run(moved));  // the job resumes from the moved checkout
  fs::remove_all(moved / "gaits");
  EXPECT_EQ(load_config(moved / "out" / "best_config.yaml").controller.gait_follower.gait,
            base.controller.gait_follower.gait);  // the copy, not the gait it came from
}

}  // namespace
}  // namespace wormtune
