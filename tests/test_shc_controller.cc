#include "wormtune/shc_controller.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <new>
#include <vector>

#include <gtest/gtest.h>

#include "wormtune/config_yaml.h"
#include "wormtune/metrics.h"
#include "wormtune/pipe.h"
#include "wormtune/simulate.h"

#include "allocation_counter.h"  // replaces operator new: one file per test binary

namespace wormtune {
namespace {

constexpr int n = 12;
constexpr double dt = 1e-3;
constexpr double l0 = 0.040;
constexpr double K = 13.0;

// A synthetic body for the controller to read: at rest, every segment at l0, no contact.
struct Body {
  std::vector<double> x, v, length, normal, shift;
  std::vector<ContactState> state;
  Body() : x(n + 1), v(n + 1, 0.0), length(n, l0), normal(n, 0.0), shift(n, 0.0), state(n, ContactState::free) {
    for (int j = 0; j <= n; ++j) x[j] = l0 * j;
  }
  ControlInput input(double t = 0.0) const { return {t, dt, x, v, length, normal, shift, state}; }
};

// Activations with only node k at its saddle.
std::vector<double> only(int k) {
  std::vector<double> a(n, 0.0);
  a[k] = 1.0;
  return a;
}

// The anchor rules are tested with fbar = 0, so that the progress mode of the other
// segments stays put, and with the paper's slip gain P_s = 5e6 N/(m s).
struct AnchorRules : ::testing::Test {
  AnchorRules() { config.anchor.P_s_N_per_m_s = 5e6; }
  ControllerConfig config;
  Body body;
  const std::vector<double> idle = std::vector<double>(n, 0.0);
  AnchorProgressLaw law() const { return AnchorProgressLaw(config, n, l0, K); }
};

TEST_F(AnchorRules, OnsetDecrementsByGRisingFromTailToHead) {
  for (int k : {0, 6, 11}) {
    AnchorProgressLaw l = law();
    EXPECT_FALSE(l.anchoring(k));
    l.update(only(k), 0.0, body.input());
    EXPECT_TRUE(l.anchoring(k));
    const double G = 20.0 * k / 11.0;  // 0 N at the tail, G_max at the head
    EXPECT_DOUBLE_EQ(l.onset_decrement(k), G);
    EXPECT_DOUBLE_EQ(l.force()[k], -G) << k;
  }
}

TEST_F(AnchorRules, SlipPressesHarderWhicheverWayItSlips) {
  for (double s : {1e-4, -1e-4}) {
    AnchorProgressLaw l = law();
    l.update(only(11), 0.0, body.input());  // onset: -20 N
    body.shift[11] = s;
    body.normal[11] = 15.0;
    l.update(only(11), 0.0, body.input());
    EXPECT_NEAR(l.force()[11], -20.0 - 5e6 * 1e-4 * dt, 1e-12) << s;  // eq. 12: -P_s |s| dt
  }
}

TEST_F(AnchorRules, WithoutSlipTheNormalForceIsDrivenToItsSetPoint) {
  AnchorProgressLaw l = law();
  l.update(only(11), 0.0, body.input());
  body.normal[11] = 25.0;  // above N_set = 15 N: ease off
  l.update(only(11), 0.0, body.input());
  EXPECT_NEAR(l.force()[11], -20.0 + 10.0 * 10.0 * dt, 1e-12);
  body.normal[11] = 5.0;  // below: press harder
  l.update(only(11), 0.0, body.input());
  EXPECT_NEAR(l.force()[11], -20.0, 1e-12);
  // A slip of 2 um (above eps_slip = 1 um) switches the normal-force term off.
  body.shift[11] = 2e-6;
  l.update(only(11), 0.0, body.input());
  EXPECT_NEAR(l.force()[11], -20.0 - 5e6 * 2e-6 * dt, 1e-12);
}

TEST_F(AnchorRules, ExitReturnsToTheOnsetForcePlusG) {
  // Slip has pressed the anchor below its onset force: the exit restores max(F, F_onset) + G,
  // i.e. the force before the onset.
  AnchorProgressLaw pressed = law();
  pressed.update(only(11), 0.0, body.input());
  body.shift[11] = 1e-4;
  for (int s = 0; s < 3; ++s) pressed.update(only(11), 0.0, body.input());
  EXPECT_NEAR(pressed.force()[11], -21.5, 1e-12);
  pressed.update(idle, 0.0, body.input());
  EXPECT_FALSE(pressed.anchoring(11));
  EXPECT_NEAR(pressed.force()[11], 0.0, 1e-12);

  // The normal-force term has eased it above the onset force: the exit adds G to it.
  AnchorProgressLaw eased = law();
  body.shift[11] = 0.0;
  body.normal[11] = 115.0;
  eased.update(only(11), 0.0, body.input());
  for (int s = 0; s < 3; ++s) eased.update(only(11), 0.0, body.input());
  eased.update(idle, 0.0, body.input());
  EXPECT_NEAR(eased.force()[11], 3.0, 1e-12);
}

TEST_F(AnchorRules, OnsetForceBeforeTheDecrementRatchetsUpByG) {
  config.anchor.onset_after_decrement = false;
  AnchorProgressLaw l = law();
  l.update(only(11), 0.0, body.input());
  body.shift[11] = 1e-4;
  l.update(only(11), 0.0, body.input());
  l.update(idle, 0.0, body.input());
  EXPECT_NEAR(l.force()[11], 20.0, 1e-12);  // max(-20.5, 0) + 20
}

TEST_F(AnchorRules, ChangePerTickIsLimitedAndForcesBounded) {
  AnchorProgressLaw l = law();
  l.update(only(11), 0.0, body.input());
  body.shift[11] = 0.1;  // -500 N per tick without the limit
  for (int s = 1; s <= 20; ++s) {
    const double before = l.force()[11];
    l.update(only(11), 0.0, body.input());
    EXPECT_DOUBLE_EQ(l.force()[11], std::max(before - 5.0, -80.0)) << s;
  }
  body.shift[11] = 0.0;
  body.normal[11] = 1e4;  // +100 N per tick without the limit
  for (int s = 1; s <= 20; ++s) {
    const double before = l.force()[11];
    l.update(only(11), 0.0, body.input());
    EXPECT_DOUBLE_EQ(l.force()[11], std::min(before + 10.0, 50.0)) << s;
  }
}

TEST_F(AnchorRules, JumpsAreCappedOnlyIfAsked) {
  config.anchor.limit_jumps = true;
  AnchorProgressLaw l = law();
  l.update(only(11), 0.0, body.input());
  EXPECT_DOUBLE_EQ(l.force()[11], -5.0);  // the 20 N decrement capped at max_drop
  body.normal[11] = 15.0;                  // at the set point: no change
  l.update(only(11), 0.0, body.input());
  l.update(idle, 0.0, body.input());
  EXPECT_DOUBLE_EQ(l.force()[11], 5.0);  // max(-5, -5) + 20 capped at +10
}

struct ProgressMode : ::testing::Test {
  ControllerConfig config;
  Body body;
  static constexpr double fbar = 5.0;
  double step = 100.0 * fbar * dt;  // R fbar dt
  std::vector<double> change(const std::vector<double>& a) {
    AnchorProgressLaw law(config, n, l0, K);
    law.update(a, fbar, body.input());
    std::vector<double> d(law.force().begin(), law.force().end());
    return d;
  }
};

// Activity travels toward the tail: node 6 active, segment 5 anchors next and 7 has just
// handed over (Fig. 4).
TEST_F(ProgressMode, BehindAnAnchorRetractsAheadOfItExtends) {
  const std::vector<double> d = change(only(6));
  EXPECT_NEAR(d[5], -0.6 * step, 1e-12);  // anterior neighbour active: retract (c1)
  EXPECT_NEAR(d[4], -0.4 * step, 1e-12);  // second: retract (c2)
  EXPECT_NEAR(d[7], +0.6 * step, 1e-12);  // posterior neighbour active: extend (c1)
  EXPECT_NEAR(d[8], +0.4 * step, 1e-12);
  EXPECT_EQ(d[3], 0.0);                   // half-way between anchors: hold
  EXPECT_EQ(d[9], 0.0);
}

TEST_F(ProgressMode, IntegratesActivationsNotFlagsWithCircularIndices) {
  std::vector<double> a(n, 0.0);
  a[0] = 0.5;  // not active, still integrated
  const std::vector<double> d = change(a);
  EXPECT_NEAR(d[11], -0.6 * 0.5 * step, 1e-12);  // the head's anterior neighbour is the tail's node
  EXPECT_NEAR(d[10], -0.4 * 0.5 * step, 1e-12);
  EXPECT_NEAR(d[1], +0.6 * 0.5 * step, 1e-12);
}

TEST_F(ProgressMode, JacobianRatiosScaleTheRetraction) {
  config.progress.jacobian_ratio = true;
  EXPECT_NEAR(change(only(6))[5], -0.6 * step, 1e-12);  // equal lengths: ratio 1
  body.length[4] = 0.050;                                // behind segment 5
  body.length[6] = 0.030;                                // ahead of it
  const SegmentLaw law{l0, K};
  auto J = [&](double l) { return l / law.height(l) / law.dspring(l); };
  EXPECT_NEAR(change(only(6))[5], -0.6 * step * J(0.050) / J(0.030), 1e-12);
  EXPECT_NEAR(change(only(4))[5], +0.6 * step, 1e-12);  // the extension is not scaled
}

TEST_F(ProgressMode, ExtensionStopsAtTheUpperBound) {
  AnchorProgressLaw law(config, n, l0, K);
  for (int s = 0; s < 2000; ++s) law.update(only(6), fbar, body.input());
  EXPECT_DOUBLE_EQ(law.force()[7], 50.0);
  EXPECT_DOUBLE_EQ(law.force()[5], -80.0);
}

TEST(ProgressRate, DwellStartsFromThePriorAndFollowsTheOnsets) {
  ProgressRate rate(ProgressConfig{}, n, 2);
  EXPECT_DOUBLE_EQ(rate.fbar(), 1.0 / 0.176);
  rate.onset(7, 1.0);
  rate.onset(6, 1.2);  // the wave dwelt 0.2 s at node 7
  EXPECT_DOUBLE_EQ(rate.fbar(), 12.0 / (11 * 0.176 + 0.2));
  rate.onset(6, 1.3);  // a re-onset without a new one of node 7: not a dwell
  EXPECT_DOUBLE_EQ(rate.fbar(), 12.0 / (11 * 0.176 + 0.2));
}

TEST(ProgressRate, CycleReadingIsSixTimesSlower) {
  ProgressConfig config;
  config.fbar = "cycle";
  config.fbar_scale = 2.0;
  ProgressRate rate(config, n, 2);
  EXPECT_DOUBLE_EQ(rate.fbar(), 2.0 / (6 * 0.176));
  rate.onset(3, 1.0);
  rate.onset(3, 2.0);
  EXPECT_DOUBLE_EQ(rate.fbar(), 2.0 * 12.0 / (11 * 6 * 0.176 + 1.0));
}

// ---- The whole controller -----------------------------------------------------------

Config controller_config(const char* type, std::uint64_t seed = 1) {
  Config c;
  c.seed = seed;
  c.controller.type = type;
  return c;
}

TEST(ShcController, FeedbackNoiseRisesWithTheNormalForce) {
  const Config config = controller_config("shc_feedback");
  ShcController c(config, NoiseFeedback::normal_force);
  ShcController b(config, NoiseFeedback::none);
  Body body;
  body.normal = {0, 1, 10, 30, 100, 300, 1000, 0, 0, 0, 0, 0};
  std::vector<double> force(n);
  c.tick(body.input(), force);
  b.tick(body.input(), force);
  for (int k = 0; k < n; ++k) {
    EXPECT_DOUBLE_EQ(c.noise()[k], 1e-12 + 3e-6 * std::pow(body.normal[k], 1.5)) << k;  // eq. 16
    EXPECT_EQ(b.noise()[k], 1e-12) << k;
  }
  for (int k = 1; k <= 6; ++k) EXPECT_GT(c.noise()[k], c.noise()[k - 1]);
  EXPECT_NEAR(c.noise()[6], 0.095, 0.001);  // "almost 0.1" at 1000 N (Table 3)
}

TEST(ShcController, TraceHoldsActivationsModesAndNoise) {
  ShcController c(controller_config("shc_feedback"), NoiseFeedback::normal_force);
  Body body;
  body.normal[3] = 50.0;
  std::vector<double> force(n);
  c.tick(body.input(), force);
  const auto trace = c.trace();
  ASSERT_EQ(trace.size(), 3u * n);
  for (int k = 0; k < n; ++k) {
    EXPECT_EQ(trace[k], c.network().activation()[k]);
    EXPECT_EQ(trace[n + k], c.network().active(k) ? 1.0 : 0.0);
    EXPECT_EQ(trace[2 * n + k], c.noise()[k]);
    EXPECT_EQ(force[k], c.law().force()[k]);
  }
  EXPECT_EQ(trace[n + 11], 1.0);  // the head-most node of each wave starts active
  EXPECT_EQ(trace[n + 5], 1.0);
}

TEST(ShcController, TickDoesNotAllocate) {
  ShcController c(controller_config("shc_feedback"), NoiseFeedback::normal_force);
  Body body;
  body.normal[2] = 40.0;
  body.shift[2] = 1e-5;
  std::vector<double> force(n);
  const long before = g_allocations;
  for (int s = 0; s < 2000; ++s) c.tick(body.input(s * dt), force);
  EXPECT_EQ(g_allocations, before);
}

// ---- Through the simulator ----------------------------------------------------------

Config paper_pipe(const char* type, std::uint64_t seed) {
  Config c = controller_config(type, seed);
  c.pipe = paper_narrowing_pipe();  // 1.6 m, 38 -> 27 mm on [0.7, 1.016] m
  return c;
}

Run run(const Config& config) {
  SimulateOptions options;
  options.record_series = false;
  return simulate(config, options);
}

TEST(ShcSimulation, SameSeedGivesBitIdenticalForces) {
  Config config = paper_pipe("shc_feedback", 3);
  config.sim.duration_s = 6.0;
  const auto first = run(config);
  const auto second = run(config);
  ASSERT_EQ(first.status, RunStatus::ok) << first.reason;
  EXPECT_EQ(first.ticks.force, second.ticks.force);
  EXPECT_EQ(first.controller_trace, second.controller_trace);
  config.seed = 4;
  EXPECT_NE(run(config).ticks.force, first.ticks.force);
}

// Measured (seeds 1-3): B 157-162 mm/s, C 141-148 mm/s in the straight 38 mm pipe.
TEST(ShcSimulation, BAndCMoveForwardInTheStraightPipe) {
  for (const char* type : {"shc", "shc_feedback"}) {
    for (std::uint64_t seed : {1, 2, 3}) {
      const Config config = controller_config(type, seed);
      const auto r = run(config);
      const Summary s = summarize(Model(config), config, r);
      ASSERT_EQ(r.status, RunStatus::ok) << type << " " << seed << ": " << r.reason;
      ASSERT_TRUE(s.speed_mps.has_value());
      std::printf("%s seed %d: %.1f mm/s\n", type, static_cast<int>(seed), *s.speed_mps * 1e3);
      EXPECT_GT(*s.speed_mps, 0.12) << type << " " << seed;
    }
  }
}

// controller.shc.waves sets the network's wave count: here 3 waves of 4 segments, the
// shortest wave eq. 8 allows. Such short waves make no reliable gait (measured over 4 s,
// seeds 1-3: -33 to 50 mm/s; 18 segments in 3 waves of 6 crawl at 155-167 mm/s), so only
// the network is checked: it starts with each wave's head-most node active and the
// activity reaches every segment.
TEST(ShcSimulation, ThreeWavesOfFourSegments) {
  for (const char* type : {"shc", "shc_feedback"}) {
    Config config = controller_config(type);
    config.controller.shc.waves = 3;
    config.sim.duration_s = 2.0;
    EXPECT_NO_THROW(validate(config, "three waves"));
    const ShcController controller(config, NoiseFeedback::none);
    EXPECT_EQ(controller.network().waves(), 3);
    for (int k = 0; k < n; ++k) {
      EXPECT_EQ(controller.network().active(k), k == 3 || k == 7 || k == 11) << k;
    }
    const auto r = run(config);
    ASSERT_EQ(r.status, RunStatus::ok) << type << ": " << r.reason;
    std::vector<bool> anchored(n, false);
    for (const auto& row : r.controller_trace) {
      for (int k = 0; k < n; ++k) anchored[k] = anchored[k] || row[n + k] == 1.0;
    }
    for (int k = 0; k < n; ++k) EXPECT_TRUE(anchored[k]) << type << " segment " << k;
  }
}

// Measured: the COM leaves the narrowing in all of seeds 1-20.
TEST(ShcSimulation, CPassesTheNarrowing) {
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    const Config config = paper_pipe("shc_feedback", seed);
    const auto r = run(config);
    const Summary s = summarize(Model(config), config, r);
    ASSERT_EQ(r.status, RunStatus::ok) << seed << ": " << r.reason;
    EXPECT_EQ(s.passed_narrowing, true) << seed;
  }
}

// How often anchoring and contact coincide after the first 2 s: of the active nodes, the
// fraction whose segment is on the wall (mean normal force over the period > 0), and of
// the contacting segments, the fraction whose node is active. Trace row r and force row r
// both describe the period after tick r.
struct Coincidence {
  double contact_given_active, active_given_contact;
};

Coincidence coincidence(const Run& r) {
  long both = 0, active = 0, contact = 0;
  for (std::size_t row = 0; row < r.controller_trace.size(); ++row) {
    if (r.ticks.t[row] < 2.0) continue;
    for (int k = 0; k < n; ++k) {
      const bool a = r.controller_trace[row][n + k] > 0.5;
      const bool c = r.ticks.mean_normal[row * n + k] > 0.0;
      both += a && c;
      active += a;
      contact += c;
    }
  }
  return {static_cast<double>(both) / active, static_cast<double>(both) / contact};
}

// Measured (seeds 1-3, narrowing pipe): 0.98-0.995 of the anchors touch the wall (about
// 0.96 with anchor.P_s = 0); 0.56-0.59 of the contacts are anchors (a segment touches
// while it retracts toward its turn and lifts off only as it extends again; the narrowing
// adds early contacts; 0.75-0.79 in the straight pipe).
TEST(ShcSimulation, UnderCAnchorsAreTheContactingSegments) {
  for (std::uint64_t seed : {1, 2, 3}) {
    const auto r = run(paper_pipe("shc_feedback", seed));
    ASSERT_EQ(r.status, RunStatus::ok) << r.reason;
    const Coincidence c = coincidence(r);
    std::printf("seed %d: contact | active %.3f, active | contact %.3f\n", static_cast<int>(seed),
                c.contact_given_active, c.active_given_contact);
    EXPECT_GT(c.contact_given_active, 0.92) << seed;
    EXPECT_GT(c.active_given_contact, 0.5) << seed;
  }
}

// Bounds on every tick; the per-tick limits on every tick that is no onset or exit (the G
// jumps are exempt unless anchor.limit_jumps), and on every tick when they are not.
void expect_within_limits(const Config& config, bool jumps_limited) {
  const ForceLimitConfig& lim = config.controller.limits;
  const Run r = run(config);
  ASSERT_EQ(r.status, RunStatus::ok) << r.reason;
  const std::vector<double>& F = r.ticks.force;
  long jumps = 0;
  for (std::size_t row = 0; row < r.controller_trace.size(); ++row) {
    for (int k = 0; k < n; ++k) {
      const double f = F[row * n + k];
      ASSERT_GE(f, lim.min_N) << row << " " << k;
      ASSERT_LE(f, lim.max_N) << row << " " << k;
      if (row == 0) continue;
      const bool mode_change = r.controller_trace[row][n + k] != r.controller_trace[row - 1][n + k];
      jumps += mode_change;
      if (mode_change && !jumps_limited) continue;
      const double change = f - F[(row - 1) * n + k];
      ASSERT_GE(change, -lim.max_drop_N - 1e-12) << row << " " << k;
      ASSERT_LE(change, lim.max_rise_N + 1e-12) << row << " " << k;
    }
  }
  EXPECT_GT(jumps, 100);
}

TEST(ShcSimulation, ForcesStayWithinTheLimits) {
  Config config = paper_pipe("shc_feedback", 2);
  expect_within_limits(config, false);
  config.controller.anchor.limit_jumps = true;
  expect_within_limits(config, true);
}

}  // namespace
}  // namespace wormtune
