// Config loading, validation, writing and --set overrides (lib/wormtune/config_yaml.h).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <tuple>
#include <vector>

#include "wormtune/config_yaml.h"

namespace wormtune {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;
using ::testing::Not;

const std::filesystem::path configs_dir =
    std::filesystem::path(__FILE__).parent_path().parent_path() / "configs";

// Every field, written out independently of config_yaml.cc's list so that a field it
// forgets to load or write makes the round trips fail.
auto fields(const Narrowing& n) { return std::tie(n.start_m, n.length_m, n.min_radius_m); }

bool same(const Config& a, const Config& b) {
  const auto all = [](const Config& c) {
    const auto& [body, fr, pipe, contact, ctrl, sim, out] =
        std::tie(c.body, c.friction, c.pipe, c.contact, c.controller, c.sim, c.output);
    std::vector<std::tuple<double, double, double>> narrowings;
    for (const auto& n : pipe.narrowings) narrowings.push_back(fields(n));
    return std::tuple(
        c.seed,
        std::tie(body.segments, body.node_mass_kg, body.link_length_m, body.spring_K_N,
                 body.torsion_k_Nm_per_rad, body.damping_Ns_per_m, body.initial_length_m,
                 body.start_m),
        std::tie(fr.mu_static, fr.mu_kinetic, fr.mu_kinetic_backward),
        std::tie(pipe.preset, pipe.length_m, pipe.radius_m, pipe.table), narrowings,
        std::tie(contact.new_contact_rule, contact.new_contact_slide_speed_mps),
        std::tie(ctrl.type, ctrl.sine.amplitude_N, ctrl.sine.offset_N, ctrl.sine.clip_N,
                 ctrl.sine.frequency_Hz, ctrl.sine.waves, ctrl.sine.ramp_s, ctrl.sine.ramp_offset),
        std::tie(ctrl.shc.alpha_per_s, ctrl.shc.gamma, ctrl.shc.zeta, ctrl.shc.eps,
                 ctrl.shc.threshold, ctrl.shc.waves),
        std::tie(ctrl.anchor.G_max_N, ctrl.anchor.P_s_N_per_m_s, ctrl.anchor.P_N_per_s,
                 ctrl.anchor.eps_slip_m, ctrl.anchor.N_set_N, ctrl.anchor.onset_after_decrement,
                 ctrl.anchor.limit_jumps),
        std::tie(ctrl.limits.max_N, ctrl.limits.min_N, ctrl.limits.max_rise_N,
                 ctrl.limits.max_drop_N),
        std::tie(ctrl.progress.R_N, ctrl.progress.c1, ctrl.progress.c2, ctrl.progress.fbar,
                 ctrl.progress.fbar_scale, ctrl.progress.jacobian_ratio),
        std::tie(ctrl.feedback.kappa, ctrl.feedback.p),
        std::tie(ctrl.playback.file, ctrl.playback.period_s, ctrl.playback.start_file),
        std::tie(sim.duration_s, sim.dt_max_s, sim.dt_min_s, sim.control_dt_s, sim.event_dt_s,
                 sim.stop_at_pipe_end),
        std::tie(out.dir, out.every_s));
  };
  return all(a) == all(b);
}

// A valid config in which every field differs from its default, with doubles that have
// no short decimal form.
Config everything_changed() {
  Config c;
  c.seed = 18446744073709551615u;
  c.body = {15, 0.1 + 0.2, 0.05, 1.0 / 3.0, 0.0, 0.25, 0.09, -0.125};  // clear of the wall
  c.friction = {0.3, 0.2, 0.1};
  c.pipe.preset = "paper_narrowing";
  c.pipe.length_m = 2.0 / 3.0;
  c.pipe.radius_m = 0.04;
  c.pipe.narrowings = {{0.1, 0.2, 0.03}, {0.5, std::nextafter(0.1, 1.0), 0.05}};
  c.pipe.table = {{0.0, 0.038}, {1e-300, 0.03}, {1.0, 0.0381}};
  c.contact = {"complementarity", 0.001};
  auto& ctrl = c.controller;
  ctrl.type = "shc_feedback";
  ctrl.sine = {60.0, -2.5, 45.0, 1.1, -1.5, 0.0, false};
  ctrl.shc = {150.0, 2.5, 0.0, 0.0, 0.5, 3};  // 3 waves of 5 segments
  ctrl.anchor = {15.0, 4e6, 12.0, 2e-6, 10.0, false, true};
  ctrl.limits = {40.0, -60.0, 8.0, 4.0};
  ctrl.progress = {90.0, 0.5, 0.3, "cycle", 1.5, true};
  ctrl.feedback = {1e-5, 2.0};
  ctrl.playback.period_s = 0.7;  // its files are read for controller.type playback only
  c.sim = {10.0, 5e-4, 1e-8, 2e-3, 1e-4, false};
  c.output = {"results/it's: a \"path\"", 0.02};
  return c;
}

Config parse(const std::string& yaml, const std::vector<std::string>& overrides = {}) {
  return parse_config(yaml, "test.yaml", overrides);
}

// The ConfigError message of parsing `yaml`, or "" (and a test failure) if it parses.
std::string error_of(const std::string& yaml, const std::vector<std::string>& overrides = {}) {
  try {
    parse(yaml, overrides);
  } catch (const ConfigError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no ConfigError for:\n" << yaml;
  return "";
}

struct BadCase {
  std::string yaml;
  std::string key;   // the dotted key the message must name
  std::string what;  // and what it must say
};

void expect_errors(const std::vector<BadCase>& cases) {
  for (const auto& c : cases) {
    SCOPED_TRACE(c.yaml);
    EXPECT_THAT(error_of(c.yaml),
                AllOf(HasSubstr("test.yaml"), HasSubstr(c.key), HasSubstr(c.what)));
  }
}

// ---- Defaults and plain reading ---------------------------------------------------------

TEST(Config, EmptyFileGivesDefaults) {
  EXPECT_TRUE(same(parse(""), Config{}));
  EXPECT_TRUE(same(parse("# only a comment\n"), Config{}));
  EXPECT_TRUE(same(parse("body:\n"), Config{}));  // an empty section
}

TEST(Config, ReadsValuesAndKeepsDefaultsForAbsentKeys) {
  const Config c = parse(
      "seed: 42\n"
      "body: {segments: 20, node_mass_kg: 0.2}\n"
      "controller:\n  type: shc\n  sine: {waves: -1.5, ramp_offset: false}\n"
      "output: {dir: results/x}\n");
  EXPECT_EQ(c.seed, 42u);
  EXPECT_EQ(c.body.segments, 20);
  EXPECT_EQ(c.body.node_mass_kg, 0.2);
  EXPECT_EQ(c.body.link_length_m, BodyConfig{}.link_length_m);
  EXPECT_EQ(c.controller.type, "shc");
  EXPECT_EQ(c.controller.sine.waves, -1.5);
  EXPECT_FALSE(c.controller.sine.ramp_offset);
  EXPECT_EQ(c.output.dir, "results/x");
}

TEST(Config, SeedIsAFullUint64) {
  EXPECT_EQ(parse("seed: 18446744073709551615").seed, 18446744073709551615u);
}

TEST(Config, ReadsNarrowingsAndTable) {
  const Config c = parse(
      "pipe:\n"
      "  narrowings:\n"
      "    - {start_m: 0.2, length_m: 0.1, min_radius_m: 0.03}\n"
      "    - {min_radius_m: 0.045, start_m: 0.9, length_m: 0.2}\n"
      "  table: [[0, 0.038], [1.6, 0.03]]\n");
  ASSERT_EQ(c.pipe.narrowings.size(), 2u);
  EXPECT_EQ(c.pipe.narrowings[1].start_m, 0.9);
  EXPECT_EQ(c.pipe.narrowings[1].length_m, 0.2);
  EXPECT_EQ(c.pipe.narrowings[1].min_radius_m, 0.045);
  ASSERT_EQ(c.pipe.table.size(), 2u);
  EXPECT_EQ(c.pipe.table[1][0], 1.6);
  EXPECT_EQ(c.pipe.table[1][1], 0.03);
}

// ---- Structure errors -------------------------------------------------------------------

TEST(Config, FileMustBeAMap) {
  EXPECT_THAT(error_of("- 1\n- 2\n"), AllOf(HasSubstr("test.yaml"), HasSubstr("must be a map")));
  EXPECT_THAT(error_of("just text"), HasSubstr("must be a map"));
}

TEST(Config, InvalidYamlNamesTheLine) {
  EXPECT_THAT(error_of("seed: 1\nbody: {segments: 3\n"),
              AllOf(HasSubstr("test.yaml:"), HasSubstr("invalid YAML")));
  // yaml-cpp's own words for this are "bad file".
  EXPECT_THAT(error_of("seed: 1\nbody: " + std::string(1000, '[') + std::string(1000, ']') + "\n"),
              AllOf(HasSubstr("test.yaml:2: invalid YAML: nested deeper than"), Not(HasSubstr("bad file"))));
  // yaml-cpp 0.7's LoadAll runs forever on these, allocating (found by tests/fuzz_configs.py).
  EXPECT_THAT(error_of("[]\n,"), HasSubstr("test.yaml:2: invalid YAML: unexpected ','"));
  EXPECT_THAT(error_of("{seed: 1}\n,"), HasSubstr("test.yaml:2: invalid YAML: unexpected ','"));
}

TEST(Config, UnknownKeysAtAnyDepthWithSuggestions) {
  expect_errors({
      {"sed: 1", "sed", "did you mean 'seed'"},
      {"bdy: {segments: 3}", "bdy", "did you mean 'body'"},
      {"body: {segmnts: 12}", "body.segmnts", "did you mean 'body.segments'"},
      {"controller: {sine: {amplitude: 1}}", "controller.sine.amplitude",
       "did you mean 'controller.sine.amplitude_N'"},
      {"controller: {shc: {alpha: 1}}", "controller.shc.alpha", "allowed in controller.shc: alpha_per_s, gamma"},
      {"colour: red", "colour", "allowed at the top: seed, body"},
  });
}

TEST(Config, SetNamesTheUnknownPartAndExplainsListEntries) {
  // An unknown section lists the keys allowed where it went wrong, not an empty list.
  EXPECT_THAT(error_of("seed: 1", {"Sim.duration_s=1"}),
              AllOf(HasSubstr("--set Sim.duration_s=1"), HasSubstr("did you mean 'sim.duration_s'"),
                    HasSubstr("allowed at the top: seed, body")));
  EXPECT_THAT(error_of("seed: 1", {"sim.durration_s=1"}), HasSubstr("allowed in sim: duration_s"));
  EXPECT_THAT(error_of("seed: 1", {"pipe.narrowings[0].start_m=0.5"}),
              AllOf(HasSubstr("pipe.narrowings[0].start_m"), HasSubstr("list entries cannot be set one by one"),
                    HasSubstr("--set 'pipe.narrowings=[{")));
  // The example fits the list: a table is a list of [x_m, r_m] pairs, and it parses.
  EXPECT_THAT(error_of("seed: 1", {"pipe.table[0]=[0, 0.03]"}),
              HasSubstr("--set 'pipe.table=[[0, 0.038], [0.7, 0.038], [0.86, 0.027], [1.02, 0.038]]'"));
  EXPECT_NO_THROW(parse("seed: 1", {"pipe.table=[[0, 0.038], [0.7, 0.038], [0.86, 0.027], [1.02, 0.038]]"}));
  EXPECT_NO_THROW(parse("seed: 1", {"pipe.narrowings=[{start_m: 0.5, length_m: 0.2, min_radius_m: 0.03}]"}));
}

TEST(Config, UnknownKeyFarFromAnyKnownOneHasNoSuggestion) {
  const std::string message = error_of("body: {colour: red}");
  EXPECT_THAT(message, AllOf(HasSubstr("body.colour"), HasSubstr("unknown key")));
  EXPECT_THAT(message, Not(HasSubstr("did you mean")));
}

TEST(Config, UnknownKeyNamesItsLine) {
  EXPECT_THAT(error_of("seed: 1\nbody:\n  segmnts: 3\n"), HasSubstr("test.yaml:3: body.segmnts"));
}

TEST(Config, SectionsMustBeMapsAndKeysPlainNames) {
  expect_errors({
      {"body: 5", "body", "expected a map of the keys segments, node_mass_kg"},
      {"controller: {sine: [1, 2]}", "controller.sine", "expected a map"},
      {"body.segments: 5", "body.segments", "may not contain '.'"},
      {"seed: 1\nseed: 2\n", "seed", "duplicate key"},
  });
}

// ---- Type errors ------------------------------------------------------------------------

TEST(Config, WrongTypes) {
  expect_errors({
      {"body: {segments: abc}", "body.segments", "expected an integer, got 'abc'"},
      {"body: {segments: 12.5}", "body.segments", "expected an integer, got '12.5'"},
      {"body: {segments: \"12\"}", "body.segments", "got the string \"12\""},
      {"body: {node_mass_kg: heavy}", "body.node_mass_kg", "expected a number, got 'heavy'"},
      {"body: {node_mass_kg: '0.1'}", "body.node_mass_kg", "got the string \"0.1\""},
      {"body: {node_mass_kg: {kg: 1}}", "body.node_mass_kg", "expected a number, got a map"},
      {"body: {node_mass_kg: [1]}", "body.node_mass_kg", "expected a number, got a list"},
      {"body: {node_mass_kg: }", "body.node_mass_kg", "got nothing (null)"},
      {"sim: {stop_at_pipe_end: yes}", "sim.stop_at_pipe_end", "expected true or false"},
      {"sim: {stop_at_pipe_end: 1}", "sim.stop_at_pipe_end", "expected true or false"},
      {"seed: -1", "seed", "expected a non-negative integer"},
      {"seed: 1.5", "seed", "expected a non-negative integer"},
      {"seed: 99999999999999999999", "seed", "out of range"},
      {"controller: {type: [sine]}", "controller.type", "expected a string, got a list"},
      {"pipe: {narrowings: 5}", "pipe.narrowings", "expected a list of {start_m, length_m"},
      {"pipe: {narrowings: [5]}", "pipe.narrowings[0]", "expected a map"},
      {"pipe: {table: {x: 1}}", "pipe.table", "expected a list of [x_m, r_m] pairs"},
      {"pipe: {table: [[0, 1, 2]]}", "pipe.table[0]", "expected an [x_m, r_m] pair"},
      {"pipe: {table: [[0, wide], [1, 0.03]]}", "pipe.table[0][1]", "expected a number"},
  });
}

TEST(Config, TypeErrorNamesItsLine) {
  EXPECT_THAT(error_of("seed: 1\nsim:\n  duration_s: soon\n"),
              HasSubstr("test.yaml:3: sim.duration_s: expected a number"));
}

// ---- Narrowing entries ------------------------------------------------------------------

TEST(Config, NarrowingEntriesAreStrict) {
  expect_errors({
      {"pipe: {narrowings: [{start_m: 0.1, length_m: 0.1, min_radius_m: 0.03},\n"
       "                    {start_m: 0.5, min_radius_m: 0.03}]}",
       "pipe.narrowings[1].length_m", "missing"},
      {"pipe: {narrowings: [{start_m: 0.1, lenght_m: 0.1, min_radius_m: 0.03}]}",
       "pipe.narrowings[0].lenght_m", "did you mean 'pipe.narrowings[0].length_m'"},
      {"pipe: {narrowings: [{start_m: 0.1, length_m: x, min_radius_m: 0.03}]}",
       "pipe.narrowings[0].length_m", "expected a number"},
  });
}

// ---- Range errors -----------------------------------------------------------------------

TEST(Config, NonFiniteNumbersAreRejectedEverywhere) {
  expect_errors({
      {"body: {node_mass_kg: .nan}", "body.node_mass_kg", "must be a finite number > 0, got .nan"},
      {"body: {start_m: .inf}", "body.start_m", "must be a finite number in [-10000, 10000], got .inf"},
      {"friction: {mu_kinetic_backward: -.inf}", "friction.mu_kinetic_backward", "finite"},
      {"controller: {limits: {min_N: -.inf}}", "controller.limits.min_N", "finite"},
      {"pipe: {narrowings: [{start_m: .nan, length_m: 0.1, min_radius_m: 0.03}]}",
       "pipe.narrowings[0].start_m", "finite"},
      {"pipe: {table: [[0, 0.038], [.inf, 0.03]]}", "pipe.table[1]", "finite"},
  });
}

TEST(Config, BodyAndFrictionRanges) {
  expect_errors({
      {"body: {segments: 2}", "body.segments", "must be an integer in [3, 10000], got 2"},
      {"body: {segments: 10001}", "body.segments", "in [3, 10000]"},
      {"body: {node_mass_kg: 0}", "body.node_mass_kg", "> 0"},
      {"body: {link_length_m: 0}", "body.link_length_m", "> 0"},
      {"body: {spring_K_N: -1}", "body.spring_K_N", "in (0, 1.0e+05]"},
      {"body: {torsion_k_Nm_per_rad: -0.1}", "body.torsion_k_Nm_per_rad", "in [0, 10000]"},
      {"body: {damping_Ns_per_m: -1}", "body.damping_Ns_per_m", "in [0, 10000]"},
      {"body: {initial_length_m: 0}", "body.initial_length_m", "> 0"},
      {"body: {link_length_m: 0.04, initial_length_m: 0.08}", "body.initial_length_m",
       "< 2 * body.link_length_m"},
      {"friction: {mu_static: -0.1}", "friction.mu_static", ">= 0"},
      {"friction: {mu_kinetic: -0.1}", "friction.mu_kinetic", ">= 0"},
      {"friction: {mu_static: 0.12, mu_kinetic: 0.2}", "friction.mu_kinetic",
       "mu_k > mu_s is not allowed"},
      {"friction: {mu_static: 0.12, mu_kinetic_backward: 0.2}", "friction.mu_kinetic_backward",
       "mu_k > mu_s is not allowed"},
  });
}

TEST(Config, TheBodyStartsClearOfTheWall) {
  expect_errors({
      // 12 segments from 0.5 m reach into the 27 mm throat of the paper's narrowing.
      {"pipe: {preset: paper_narrowing}\nbody: {start_m: 0.5}", "test.yaml:2: body.start_m: ", "inside the pipe wall"},
      // The error names the key that was set, at its line.
      {"pipe: {radius_m: 0.03}", "test.yaml:1: pipe.radius_m: ", "exceeds the pipe's diameter"},
      {"seed: 1\nbody: {initial_length_m: 0.02}\npipe: {radius_m: 0.0385}", "test.yaml:2: body.initial_length_m: ",
       "inside the pipe wall"},
  });
  // A --set is the latest word: 40 segments from the file's start reach into the narrowing.
  EXPECT_THAT(error_of("pipe: {preset: paper_narrowing}\nbody: {start_m: 0.0}", {"body.segments=40"}),
              HasSubstr("--set body.segments=40: body.segments: puts segment 20"));
  // Touching is fine: a body at the contact length of a 38 mm pipe (h = 2 r).
  const double contact_length = 2.0 * std::sqrt(0.04 * 0.04 - 0.038 * 0.038);
  EXPECT_NO_THROW(parse("body: {initial_length_m: " + std::to_string(contact_length) + "}"));
  // A wider body start past the narrowing, or a longer (flatter) one, is clear.
  EXPECT_NO_THROW(parse("pipe: {preset: paper_narrowing}\nbody: {start_m: 1.05}"));
  EXPECT_NO_THROW(parse("pipe: {radius_m: 0.03}\nbody: {initial_length_m: 0.06}"));
}

TEST(Config, BackwardFrictionMayBeNegativeOrUpToStatic) {
  EXPECT_EQ(parse("friction: {mu_kinetic_backward: -1}").friction.mu_kinetic_backward, -1);
  EXPECT_EQ(
      parse("friction: {mu_static: 0.12, mu_kinetic_backward: 0.12}").friction.mu_kinetic_backward,
      0.12);
  EXPECT_EQ(parse("friction: {mu_kinetic_backward: 0}").friction.mu_kinetic_backward, 0);
}

TEST(Config, PipeRanges) {
  expect_errors({
      {"pipe: {radius_m: 0}", "pipe.radius_m", "> 0"},
      {"pipe: {length_m: -1}", "pipe.length_m", "> 0"},
      {"pipe: {preset: bent}", "pipe.preset",
       "must be one of straight, paper_narrowing, got 'bent'"},
      {"pipe: {narrowings: [{start_m: 0.1, length_m: 0, min_radius_m: 0.03}]}",
       "pipe.narrowings[0].length_m", "in (0, 1.0e+09]"},
      // Far beyond any pipe, where sampling the pieces would overflow (1e307 once passed).
      {"pipe: {narrowings: [{start_m: 1e307, length_m: 1, min_radius_m: 0.001}]}",
       "pipe.narrowings[0].start_m", "in [-1.0e+09, 1.0e+09], got 1.0e+307"},
      {"pipe: {narrowings: [{start_m: 0, length_m: 1e10, min_radius_m: 0.001}]}",
       "pipe.narrowings[0].length_m", "in (0, 1.0e+09], got 1.0e+10"},
      {"pipe: {narrowings: [{start_m: 0.1, length_m: 0.1, min_radius_m: 0.03},\n"
       "                    {start_m: 0.5, length_m: 0.1, min_radius_m: -0.01}]}",
       "pipe.narrowings[1].min_radius_m", "> 0"},
      {"pipe: {narrowings: [{start_m: 0.5, length_m: 0.2, min_radius_m: 0.005},\n"
       "                    {start_m: 0.5, length_m: 0.2, min_radius_m: 0.005}]}",
       "pipe.narrowings", "the radius is -0.028"},
      {"pipe: {table: [[0, 0.038]]}", "pipe.table", "at least 2"},
      {"pipe: {table: [[0, 0.038], [0, 0.03]]}", "pipe.table[1]", "increase strictly"},
      {"pipe: {table: [[0, 0.038], [1, 0.03], [0.5, 0.03]]}", "pipe.table[2]", "increase strictly"},
      {"pipe: {table: [[0, 0.038], [1, 0]]}", "pipe.table[1]", "r_m must be a finite number > 0"},
  });
}

TEST(Config, ContactControllerAndOutputRanges) {
  expect_errors({
      {"contact: {new_contact_rule: sticky}", "contact.new_contact_rule",
       "one of paper, complementarity"},
      {"controller: {type: pid}", "controller.type", "one of sine, shc, shc_feedback"},
      {"controller: {sine: {amplitude_N: -1}}", "controller.sine.amplitude_N", "in [0, 1.0e+05]"},
      {"controller: {sine: {clip_N: 0}}", "controller.sine.clip_N", "in (0, 1.0e+05]"},
      {"controller: {sine: {frequency_Hz: 0}}", "controller.sine.frequency_Hz", "> 0"},
      {"controller: {sine: {ramp_s: -1}}", "controller.sine.ramp_s", ">= 0"},
      {"controller: {sine: {waves: 0}}", "controller.sine.waves", "!= 0"},
      {"controller: {shc: {alpha_per_s: 0}}", "controller.shc.alpha_per_s", "in (0, 1.0e+06]"},
      {"controller: {shc: {gamma: 0}}", "controller.shc.gamma", "in (0, 1.0e+06]"},
      {"controller: {shc: {zeta: -1}}", "controller.shc.zeta", "in [0, 1.0e+06]"},
      {"controller: {shc: {eps: -1e-12}}", "controller.shc.eps", "in [0, 1]"},
      {"controller: {shc: {eps: 1e300}}", "controller.shc.eps", "in [0, 1]"},
      {"controller: {shc: {threshold: 0}}", "controller.shc.threshold", "in (0, 1)"},
      {"controller: {shc: {threshold: 1}}", "controller.shc.threshold", "in (0, 1)"},
      {"controller: {shc: {waves: 0}}", "controller.shc.waves", "must be an integer >= 1, got 0"},
      {"controller: {shc: {waves: 1.5}}", "controller.shc.waves", "expected an integer"},
      {"controller: {limits: {min_N: 60, max_N: 50}}", "controller.limits.min_N",
       "must be < controller.limits.max_N"},
      {"controller: {limits: {max_rise_N: 0}}", "controller.limits.max_rise_N", "in (0, 1.0e+05]"},
      {"controller: {limits: {max_drop_N: 0}}", "controller.limits.max_drop_N", "in (0, 1.0e+05]"},
      {"controller: {progress: {fbar: mean}}", "controller.progress.fbar", "one of dwell, cycle"},
      {"controller: {feedback: {kappa: -1}}", "controller.feedback.kappa", "in [0, 1]"},
      {"controller: {feedback: {p: 0}}", "controller.feedback.p", "in (0, 10]"},
      {"output: {every_s: 0}", "output.every_s", "> 0"},
      {"output: {dir: ''}", "output.dir", "must not be empty"},
      // The step clock's 64-bit units, and the tick count's long.
      {"sim: {dt_min_s: 1e-22}", "sim.dt_min_s", "must be >= sim.control_dt_s / 2^50"},
      {"sim: {duration_s: 1e20}", "sim.duration_s", "at most 1e9 control periods"},
      {"output: {every_s: 1e300}", "output.every_s", "at most 1e9 control periods"},
      // A body that starts past the far end would stop before its first step.
      {"body: {segments: 400}", "body.segments", "beyond the pipe's far end at 1.6 m"},
      {"body: {start_m: 1.7}", "body.start_m", "beyond the pipe's far end at 1.6 m"},
  });
  EXPECT_NO_THROW(parse("body: {segments: 400}\nsim: {stop_at_pipe_end: false}"));
  EXPECT_NO_THROW(parse("body: {start_m: 1.12}"));  // 12 x 40 mm: the head exactly at the end
}

// Finite values far outside what a robot of this kind can be, which used to reach the
// solver and fail there (an offset of -1e308 N as a solver_failure), name their key.
TEST(Config, AbsurdFiniteValuesAreRangeErrors) {
  expect_errors({
      {"controller: {sine: {offset_N: -1e308}}", "controller.sine.offset_N", "in [-1.0e+05, 1.0e+05]"},
      {"controller: {sine: {amplitude_N: 1e30}}", "controller.sine.amplitude_N", "in [0, 1.0e+05]"},
      {"controller: {limits: {min_N: -2e5}}", "controller.limits.min_N", "in [-1.0e+05, 1.0e+05]"},
      {"controller: {progress: {R_N: 1e6}}", "controller.progress.R_N", "in (0, 1.0e+05]"},
      {"body: {spring_K_N: 1e30}", "body.spring_K_N", "in (0, 1.0e+05]"},
      {"body: {torsion_k_Nm_per_rad: 1e30}", "body.torsion_k_Nm_per_rad", "in [0, 10000]"},
      {"body: {damping_Ns_per_m: 1e30}", "body.damping_Ns_per_m", "in [0, 10000]"},
      {"body: {start_m: -1e30}", "body.start_m", "in [-10000, 10000]"},
      {"controller: {shc: {alpha_per_s: 1e308}}", "controller.shc.alpha_per_s", "in (0, 1.0e+06]"},
      {"controller: {shc: {zeta: 1e308}}", "controller.shc.zeta", "in [0, 1.0e+06]"},
      {"controller: {feedback: {p: 1e3}}", "controller.feedback.p", "in (0, 10]"},
      {"controller: {feedback: {kappa: 2}}", "controller.feedback.kappa", "in [0, 1]"},
      // A 0.05 s run of one 1e6 s control period would last 1e6 s.
      {"sim: {control_dt_s: 1e6}", "sim.control_dt_s", "in (0, 1]"},
  });
  // The edges are allowed.
  EXPECT_NO_THROW(parse("controller: {sine: {offset_N: -1e5, amplitude_N: 1e5, clip_N: 1e5}}"));
  EXPECT_NO_THROW(parse("body: {start_m: -1e4}\nsim: {control_dt_s: 1, dt_max_s: 1, event_dt_s: 1}"));
}

TEST(Config, OneYamlDocumentPerConfig) {
  EXPECT_THAT(error_of("sim: {duration_s: 1}\n---\nsim: {duration_s: 2}\n"),
              AllOf(HasSubstr("test.yaml:3"), HasSubstr("2 YAML documents")));
  EXPECT_EQ(parse("---\nsim: {duration_s: 2}\n---\n").sim.duration_s, 2.0);  // markers around one
}

// Eq. 8's network needs whole waves of at least 4 segments, but only B and C have one.
TEST(Config, ShcControllersNeedWholeWavesOfFourSegments) {
  expect_errors({
      {"body: {segments: 7}\ncontroller: {type: shc}", "body.segments",
       "must be a whole multiple of controller.shc.waves = 2 with at least 4 segments (SHC "
       "nodes) per wave (controller.type shc), got 7"},
      {"body: {segments: 6}\ncontroller: {type: shc_feedback}", "body.segments",
       "at least 4 segments"},
      {"body: {segments: 12}\ncontroller: {type: shc, shc: {waves: 5}}", "body.segments",
       "controller.shc.waves = 5"},
      {"body: {segments: 12}\ncontroller: {type: shc, shc: {waves: 4}}", "body.segments",
       "at least 4 segments"},
  });
  EXPECT_THAT(error_of("controller: {type: shc}\nbody:\n  segments: 7\n"),
              HasSubstr("test.yaml:3: body.segments"));
  EXPECT_THAT(error_of("body: {segments: 7}", {"controller.type=shc"}),
              HasSubstr("body.segments"));
  EXPECT_EQ(parse("body: {segments: 7}").body.segments, 7);  // sine: any n >= 3
  EXPECT_EQ(parse("body: {segments: 7}\ncontroller: {shc: {waves: 2}}").body.segments, 7);
  const Config three = parse("body: {segments: 12}\ncontroller: {type: shc, shc: {waves: 3}}");
  EXPECT_EQ(three.controller.shc.waves, 3);
  EXPECT_EQ(parse("body: {segments: 4}\ncontroller: {type: shc, shc: {waves: 1}}").body.segments,
            4);
  Config built;  // as reproduce's plan expansion checks its configs
  built.body.segments = 7;
  built.controller.type = "shc";
  EXPECT_THROW(validate(built, "built"), ConfigError);
}

TEST(Config, TimeStepRules) {
  expect_errors({
      {"sim: {duration_s: 0}", "sim.duration_s", "> 0"},
      {"sim: {dt_min_s: 0}", "sim.dt_min_s", "> 0"},
      {"sim: {dt_min_s: 1e-3, event_dt_s: 1e-4}", "sim.event_dt_s", "must be >= sim.dt_min_s"},
      {"sim: {event_dt_s: 2e-3, dt_max_s: 1e-3}", "sim.dt_max_s", "must be >= sim.event_dt_s"},
      {"sim: {dt_max_s: 2e-3, event_dt_s: 1e-4, control_dt_s: 1e-3}", "sim.control_dt_s",
       "must be >= sim.dt_max_s"},
      {"sim: {dt_max_s: 4e-4, event_dt_s: 1e-4, control_dt_s: 1e-3}", "sim.control_dt_s",
       "integer multiple of sim.dt_max_s"},
  });
  // 1e-3 / 1e-4 is not exactly 10 in binary; the 1e-9 tolerance accepts it.
  EXPECT_EQ(parse("sim: {dt_max_s: 1e-4, event_dt_s: 1e-4, control_dt_s: 1e-3}").sim.dt_max_s,
            1e-4);
  EXPECT_EQ(
      parse("sim: {dt_max_s: 1.0e-4, event_dt_s: 5.0e-5, control_dt_s: 3.0e-3}").sim.control_dt_s,
      3e-3);
}

// Unless set, sim.event_dt_s follows sim.dt_max_s: a finer step is one override, and the
// resolved config states the value it followed; set explicitly, it stays.
TEST(Config, EventStepFollowsTheLargestStepUnlessSet) {
  const Config finer = parse("seed: 1", {"sim.dt_max_s=0.00025"});
  EXPECT_EQ(finer.sim.dt_max_s, 0.00025);
  EXPECT_EQ(finer.sim.event_dt_s, 0.00025);
  EXPECT_THAT(to_yaml(finer), HasSubstr("event_dt_s: 0.00025"));
  EXPECT_EQ(parse("sim: {dt_max_s: 5.0e-4}").sim.event_dt_s, 5e-4);
  EXPECT_EQ(parse("sim: {dt_max_s: 5.0e-4, event_dt_s: 1.0e-4}").sim.event_dt_s, 1e-4);
  EXPECT_EQ(parse("seed: 1", {"sim.dt_max_s=0.0005", "sim.event_dt_s=0.0001"}).sim.event_dt_s, 1e-4);
  EXPECT_THAT(error_of("sim: {event_dt_s: 2.0e-3}", {"sim.dt_max_s=0.001"}), HasSubstr("must be >= sim.event_dt_s"));
  // The resolved config reads back to itself.
  EXPECT_EQ(to_yaml(parse(to_yaml(finer))), to_yaml(finer));
  // A resolved config states event_dt_s = dt_max_s (no refinement): checking a tuned
  // result at a finer step is still the one override, and the refinement stays off.
  const std::string resolved = to_yaml(parse("seed: 1"));
  const Config checked = parse(resolved, {"sim.dt_max_s=0.00025"});
  EXPECT_EQ(checked.sim.event_dt_s, 0.00025);
  // A file that refines events below its step keeps that.
  EXPECT_EQ(parse("sim: {dt_max_s: 1.0e-3, event_dt_s: 1.0e-4}", {"sim.dt_max_s=0.0005"}).sim.event_dt_s, 1e-4);
}

TEST(Config, RangeErrorsNameTheLine) {
  EXPECT_THAT(error_of("seed: 1\nbody:\n  node_mass_kg: -1\n"),
              HasSubstr("test.yaml:3: body.node_mass_kg"));
  EXPECT_THAT(error_of("friction:\n  mu_static: 0.5\n  mu_kinetic: 0.6\n"),
              HasSubstr("test.yaml:3: friction.mu_kinetic"));
  EXPECT_THAT(
      error_of("pipe:\n  narrowings:\n    - {start_m: 0, length_m: 0.1, min_radius_m: 0.03}\n"
               "    - {start_m: 1, length_m: 0, min_radius_m: 0.03}\n"),
      HasSubstr("test.yaml:4: pipe.narrowings[1].length_m"));
}

TEST(Config, ValidateNamesItsOrigin) {
  Config c;
  c.friction.mu_kinetic = 0.5;
  try {
    validate(c, "my origin");
    FAIL() << "no ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), AllOf(HasSubstr("my origin"), HasSubstr("friction.mu_kinetic"),
                                HasSubstr("mu_k > mu_s is not allowed")));
  }
  EXPECT_NO_THROW(validate(Config{}, "defaults"));
  EXPECT_NO_THROW(validate(everything_changed(), "everything_changed"));
}

// ---- Presets ----------------------------------------------------------------------------

TEST(Config, PaperNarrowingPreset) {
  const PipeConfig p = parse("pipe: {preset: paper_narrowing}").pipe;
  EXPECT_EQ(p.preset, "paper_narrowing");
  EXPECT_EQ(p.length_m, 1.6);
  EXPECT_EQ(p.radius_m, 0.038);
  ASSERT_EQ(p.narrowings.size(), 1u);
  EXPECT_EQ(p.narrowings[0].start_m, 0.7);
  EXPECT_EQ(p.narrowings[0].length_m, 0.316);
  EXPECT_EQ(p.narrowings[0].min_radius_m, 0.027);
}

TEST(Config, ExplicitPipeKeysOverrideThePresetWhereverTheyAre) {
  const PipeConfig after =
      parse("pipe: {preset: paper_narrowing, radius_m: 0.05, narrowings: []}").pipe;
  EXPECT_EQ(after.radius_m, 0.05);
  EXPECT_TRUE(after.narrowings.empty());
  EXPECT_EQ(after.length_m, 1.6);
  const PipeConfig before = parse("pipe: {length_m: 2.0, preset: paper_narrowing}").pipe;
  EXPECT_EQ(before.length_m, 2.0);
  EXPECT_EQ(before.narrowings.size(), 1u);
  // A preset from --set still yields to the file's explicit keys.
  const PipeConfig set = parse("pipe: {radius_m: 0.05}", {"pipe.preset=paper_narrowing"}).pipe;
  EXPECT_EQ(set.radius_m, 0.05);
  EXPECT_EQ(set.narrowings.size(), 1u);
}

// ---- Overrides --------------------------------------------------------------------------

TEST(Config, OverridesReplaceFileValues) {
  const Config c = parse("seed: 3\nsim: {duration_s: 5}\n",
                         {"seed=7", "sim.duration_s=2.5", "controller.type=shc", "seed=8",
                          "pipe.narrowings=[{start_m: 0.5, length_m: 0.2, min_radius_m: 0.03}]"});
  EXPECT_EQ(c.seed, 8u);  // the last --set of a key wins
  EXPECT_EQ(c.sim.duration_s, 2.5);
  EXPECT_EQ(c.controller.type, "shc");
  ASSERT_EQ(c.pipe.narrowings.size(), 1u);
  EXPECT_EQ(c.pipe.narrowings[0].start_m, 0.5);
  EXPECT_EQ(c.pipe.narrowings[0].length_m, 0.2);
  EXPECT_EQ(c.pipe.narrowings[0].min_radius_m, 0.03);
}

TEST(Config, BadOverrides) {
  EXPECT_THAT(
      error_of("", {"sim.bogus=1"}),
      AllOf(HasSubstr("test.yaml"), HasSubstr("--set sim.bogus=1"), HasSubstr("unknown key")));
  EXPECT_THAT(error_of("", {"sim.duraton_s=1"}), HasSubstr("did you mean 'sim.duration_s'"));
  EXPECT_THAT(error_of("", {"seed"}), AllOf(HasSubstr("--set seed"), HasSubstr("no '='")));
  EXPECT_THAT(error_of("", {"sim.duration_s=soon"}),
              AllOf(HasSubstr("--set sim.duration_s=soon"), HasSubstr("expected a number")));
  EXPECT_THAT(error_of("", {"body.segments=2"}),
              AllOf(HasSubstr("--set body.segments=2"), HasSubstr("in [3, 10000]")));
  EXPECT_THAT(error_of("", {"body=[1]"}), AllOf(HasSubstr("body"), HasSubstr("is a section")));
  EXPECT_THAT(error_of("", {"seed=[1"}), AllOf(HasSubstr("seed"), HasSubstr("invalid YAML")));
  EXPECT_THAT(error_of("", {"pipe.narrowings=[{start_m: 0.5, length_m: 0.2}]"}),
              AllOf(HasSubstr("--set"), HasSubstr("pipe.narrowings[0].min_radius_m"),
                    HasSubstr("missing")));
}

// ---- Writing ----------------------------------------------------------------------------

TEST(Config, RoundTripIsExact) {
  for (const Config& c : {Config{}, everything_changed()}) {
    const std::string yaml = to_yaml(c);
    SCOPED_TRACE(yaml);
    const Config back = parse(yaml);
    EXPECT_TRUE(same(back, c));
    EXPECT_EQ(to_yaml(back), yaml);
  }
}

// A resolved config holds what its run reads: the sections of the controllers it does not
// run are left out where they hold their defaults (so that a new key or default of one
// controller leaves the others' resolved configs as they are), kept where they do not, and
// controller.sine.ramp_s, the start of the metrics' post-ramp window for every controller,
// is always there. Each text reads back as the config it came from.
TEST(Config, ResolvedConfigsLeaveOutOnlyTheSectionsTheirRunDoesNotRead) {
  const auto sections = [](const std::string& yaml) {
    std::vector<std::string> found;
    for (const char* s : {"sine", "shc", "anchor", "limits", "progress", "feedback", "playback", "gait_follower"}) {
      if (yaml.find(std::string("\n  ") + s + ":\n") != std::string::npos) found.emplace_back(s);
    }
    return found;
  };
  using Sections = std::vector<std::string>;
  for (const auto& [text, expected, ramp_only] :
       {std::tuple{"controller: {type: sine}", Sections{"sine"}, false},
        std::tuple{"controller: {type: shc}", Sections{"sine", "shc", "anchor", "limits", "progress"}, true},
        std::tuple{"controller: {type: shc_feedback}", Sections{"sine", "shc", "anchor", "limits", "progress", "feedback"}, true},
        std::tuple{"controller: {type: shc, sine: {ramp_s: 3}}", Sections{"sine", "shc", "anchor", "limits", "progress"}, true},
        std::tuple{"controller: {type: sine, shc: {gamma: 4}}", Sections{"sine", "shc"}, false},
        std::tuple{"controller: {type: shc, sine: {amplitude_N: 60}}", Sections{"sine", "shc", "anchor", "limits", "progress"}, false}}) {
    SCOPED_TRACE(text);
    const Config c = parse(text);
    const std::string yaml = to_yaml(c);
    EXPECT_EQ(sections(yaml), expected) << yaml;
    EXPECT_THAT(yaml, HasSubstr("\n    ramp_s: "));
    EXPECT_EQ(yaml.find("amplitude_N") == std::string::npos, ramp_only) << yaml;
    EXPECT_TRUE(same(parse(yaml), c));
  }
  EXPECT_THAT(to_yaml(parse("controller: {type: sine, shc: {gamma: 4}}")), HasSubstr("gamma: 4"));
  EXPECT_EQ(sections(to_yaml_every_section(Config{})),
            (Sections{"sine", "shc", "anchor", "limits", "progress", "feedback", "playback", "gait_follower"}));
}

TEST(Config, ShippedConfigsRoundTrip) {
  for (const char* name : {"paper_sine_straight.yaml", "paper_sine_narrowing.yaml"}) {
    SCOPED_TRACE(name);
    const Config c = load_config(configs_dir / name);
    EXPECT_TRUE(same(parse(to_yaml(c)), c));
  }
}

TEST(Config, WritesThePresetsPipeExplicitly) {
  const std::string yaml = to_yaml(parse("pipe: {preset: paper_narrowing}"));
  EXPECT_THAT(yaml, HasSubstr("preset: paper_narrowing"));
  EXPECT_THAT(yaml,
              HasSubstr("narrowings: [{start_m: 0.7, length_m: 0.316, min_radius_m: 0.027}]"));
}

TEST(Config, WritesExponentsWithADecimalPoint) {
  EXPECT_THAT(to_yaml(Config{}), HasSubstr("dt_min_s: 1.0e-07"));  // PyYAML reads 1e-07 as text
}

// ---- Files ------------------------------------------------------------------------------

TEST(Config, ShippedConfigsLoad) {
  const Config straight = load_config(configs_dir / "paper_sine_straight.yaml");
  EXPECT_EQ(straight.pipe.preset, "straight");
  EXPECT_EQ(straight.pipe.radius_m, 0.038);
  EXPECT_EQ(straight.pipe.length_m, 1.6);
  EXPECT_TRUE(straight.pipe.narrowings.empty());
  EXPECT_EQ(straight.controller.type, "sine");
  EXPECT_EQ(straight.controller.sine.amplitude_N, 70.0);
  EXPECT_EQ(straight.controller.sine.offset_N, 7.5);
  EXPECT_EQ(straight.controller.sine.clip_N, 50.0);
  EXPECT_EQ(straight.controller.sine.frequency_Hz, 0.95);
  EXPECT_EQ(straight.controller.sine.waves, 2.0);
  EXPECT_EQ(straight.sim.duration_s, 14.0);
  EXPECT_EQ(straight.output.dir, "results/paper_sine_straight");

  const Config narrowing = load_config(configs_dir / "paper_sine_narrowing.yaml");
  EXPECT_EQ(narrowing.pipe.preset, "paper_narrowing");
  ASSERT_EQ(narrowing.pipe.narrowings.size(), 1u);
  EXPECT_EQ(narrowing.pipe.narrowings[0].min_radius_m, 0.027);
  EXPECT_EQ(narrowing.output.dir, "results/paper_sine_narrowing");
  // Apart from the pipe and the output directory the two runs are the same.
  Config aligned = narrowing;
  aligned.pipe = straight.pipe;
  aligned.output.dir = straight.output.dir;
  EXPECT_TRUE(same(aligned, straight));
}

TEST(Config, LoadConfigReadsAFileAndAppliesOverrides) {
  const auto file = std::filesystem::path(::testing::TempDir()) / "wormtune_test_config.yaml";
  std::ofstream(file) << "seed: 5\nbody:\n  segments: 2\n";
  try {
    load_config(file);
    ADD_FAILURE() << "no ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), HasSubstr(file.string() + ":3: body.segments"));
  }
  const Config c = load_config(file, std::vector<std::string>{"body.segments=4"});
  EXPECT_EQ(c.seed, 5u);
  EXPECT_EQ(c.body.segments, 4);
  std::filesystem::remove(file);
}

TEST(Config, MissingFileIsAClearError) {
  const auto file = std::filesystem::path(::testing::TempDir()) / "wormtune_no_such_config.yaml";
  try {
    load_config(file);
    FAIL() << "no ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), AllOf(HasSubstr(file.string()), HasSubstr("no such file")));
  }
}

}  // namespace
}  // namespace wormtune
