// wormtune simulate CONFIG: one run, its metrics and its result files.
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <iomanip>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "commands.h"
#include "io/output_lock.h"
#include "optim/run/interrupt.h"
#include "io/results.h"
#include "wormtune/config_yaml.h"
#include "wormtune/metrics.h"
#include "wormtune/model.h"
#include "wormtune/simulate.h"

namespace wormtune::cli {
namespace {

struct SimulateArgs {
  std::string config;
  std::vector<std::string> overrides;
  std::string out;
  bool quiet = false;
};

constexpr const char* kFooter =
    R"(Runs the body under the config's controller in its pipe, from rest (or a playback's
start state), until sim.duration_s or until the worm leaves the pipe (sim.stop_at_pipe_end:
the head out of its far end, or the whole body backward out of its entrance); prints
progress, then a short summary.

Controllers (controller.type): sine (A, eq. 6), shc (B), shc_feedback (C), and playback:
a periodic table of actuator forces played open loop, as 'wormtune gait' replays its gaits:
  controller: {type: playback, playback: {file: forces.csv, period_s: 1.05,
                                          start_file: start.csv}}
  file        CSV with the header t_s,F1_N,...,Fn_N (n = body.segments) and one row per
              sample of one period, row r at t = r period_s / rows; linearly interpolated,
              repeated every period_s
  start_file  optional CSV of one row, the body's state at t = 0 (instead of rest): header
              x0_m..xn_m,v0_mps..vn_mps,mode1..moden,anchor1_m..anchorn_m,N1_N..Nn_N,
              T1_N..Tn_N (mode as in series.csv)
  Relative paths are relative to the config file's directory (to the current directory
  in a --set); a bad file is an error naming its line.
and gait_follower (D): a gait of 'wormtune gait' followed closed loop, starting on it
(docs/follower.md; configs/paper_gait_follower_narrowing.yaml):
  controller:
    type: gait_follower
    gait_follower: {file: ../results/gait/paper_095Hz_follower/gait.csv}  # from configs/
  (the gait's gait.json works too)

Files written to the output directory (each one complete or absent):
  summary.json          the metrics (speeds, energies, cost of transport, forces, solver
                        statistics), the run's status, and "files": each data file's
                        size and checksum (a resume reuses the run only while they
                        match); written last, also on failure
  series.csv            the time series at output.every_s (rounded to whole control
                        periods): time, COM, the stored energies and every ledger term
                        since t = 0, and per node position, per segment length, contact
                        state (0 free, 1 stick, 2 impact: landed in this step and sticks,
                        3 sliding backward, 4 sliding forward) and per-wall N, T, force F
  config.resolved.yaml  every parameter with its value: 'wormtune simulate' on it redoes
                        the run bit for bit
  playback_forces.csv,  a playback's table and start state, which config.resolved.yaml
  playback_start.csv    names (copies: the directory reruns wherever it is moved)
  controller_trace.csv  the controller's internal signals per tick (SHC controllers)
  timing.json           the wall time (not a result: it differs between runs)
  .wormtune.lock        held while a job writes here (see docs/guarantees.md)

Exit codes:
  0  the run finished
  1  another error, e.g. a result file could not be written
  2  bad arguments or an invalid config (the message names the file and the key)
  3  the simulation failed (solver failure, length limit, non-finite state, an energy
     ledger that did not close, or a record beyond its 4 GiB memory budget);
     summary.json says why

Plots of a run (kymograph, energies and cost of transport, forces; SHC activations):
  /usr/bin/python3 scripts/plot_run.py DIR   -> DIR/plots/

Every config key, its unit and default: see docs/configuration.md, or wormtune config --defaults.)";

// "123.4" with `digits` decimals after scaling, or "n/a" for a metric without a value.
std::string fixed(std::optional<double> v, int digits, double scale = 1) {
  if (!v) return "n/a";
  std::ostringstream s;
  s << std::fixed << std::setprecision(digits) << *v * scale;
  std::string text = s.str();
  if (text.front() == '-' && text.find_first_not_of("-0.") == std::string::npos) text.erase(0, 1);  // no "-0.0"
  return text;
}

void print_summary(std::ostream& out, const Summary& s, const std::string& dir) {
  out << "status     " << s.status << "\n"
      << "speed      " << fixed(s.speed_mps, 1, 1e3) << " mm/s (straight "
      << fixed(s.speed_straight_mps, 1, 1e3) << ", narrowing "
      << fixed(s.speed_narrowing_mps, 1, 1e3) << ")\n"
      << "slip loss  " << fixed(s.slip_loss_J, 3) << " J over " << fixed(s.distance_m, 3)
      << " m\n"
      << "COT        " << fixed(s.cot_steady_J_per_kg_m, 3) << " J/(kg m) steady, "
      << fixed(s.cot_max_J_per_kg_m, 3) << " max over 1 s\n"
      << "steps      " << s.steps << " in " << fixed(s.sim_time_s, 3) << " s simulated, "
      << fixed(s.wall_time_s, 2) << " s wall time\n"
      << "results    " << dir << "\n";
}

// The run's memory budget: 4 GiB, or for the test suite (which cannot fill 4 GiB on a CI
// machine) WORMTUNE_TEST_MAX_RECORD_BYTES bytes (docs/guarantees.md). Not a config key: a
// result never depends on it, only whether the run ends with memory_limit.
std::size_t record_budget() {
  const char* text = std::getenv("WORMTUNE_TEST_MAX_RECORD_BYTES");
  if (text == nullptr) return SimulateOptions{}.max_record_bytes;
  std::size_t bytes = 0;
  const char* end = text + std::char_traits<char>::length(text);
  if (const auto [at, error] = std::from_chars(text, end, bytes); error != std::errc() || at != end || bytes == 0)
    throw ConfigError(std::string("WORMTUNE_TEST_MAX_RECORD_BYTES: expected a number of bytes > 0, got '") + text + "'");
  return bytes;
}

int run_simulate(const SimulateArgs& args) {
  catch_interrupts();
  Config config = load_config(args.config, args.overrides);
  if (!args.out.empty()) config.output.dir = args.out;

  SimulateOptions options;
  options.max_record_bytes = record_budget();
  options.progress = [duration = config.sim.duration_s, quiet = args.quiet](double t) {
    stop_if_interrupted();  // abandoned, the run writes nothing
    if (!quiet) std::cerr << std::fixed << std::setprecision(1) << "t = " << t << " s / " << duration << " s\n";
  };
  const double interval = sample_every_ticks(config) * config.sim.control_dt_s;
  if (std::abs(interval - config.output.every_s) > 1e-9 * interval) {
    std::cerr << "note: output.every_s = " << config.output.every_s
              << " s is not a whole number of control periods (sim.control_dt_s = "
              << config.sim.control_dt_s << " s): the time series is sampled every " << interval
              << " s\n";
  }
  const double lasts = control_ticks(config.sim) * config.sim.control_dt_s;
  if (std::abs(lasts - config.sim.duration_s) > 1e-9 * lasts) {
    std::cerr << "note: sim.duration_s = " << config.sim.duration_s
              << " s is not a whole number of control periods (sim.control_dt_s = "
              << config.sim.control_dt_s << " s): the run lasts up to " << lasts << " s\n";
  }
  const OutputLock lock(config.output.dir, "simulate");
  prepare_output_dir(config.output.dir);
  const Run run = simulate(config, options);
  const Summary summary = summarize(Model(config), config, run);
  write_results(config.output.dir, config, run, summary);
  print_summary(std::cout, summary, config.output.dir);

  if (run.status != RunStatus::ok) {
    std::cerr << "simulation failed (" << summary.status << "): " << run.reason << "\n";
    return kExitRunFailed;
  }
  return kExitOk;
}

}  // namespace

Command add_simulate_command(CLI::App& app) {
  auto args = std::make_shared<SimulateArgs>();
  CLI::App* sub = app.add_subcommand("simulate", "run one simulation and write its results");
  sub->add_option("CONFIG", args->config, "the run's YAML config file")
      ->required()
      ->check(CLI::ExistingFile);
  sub->add_option("--set", args->overrides,
                  "override a config key, its value read as YAML (sim.duration_s=5); repeatable")
      ->type_name("KEY=VALUE")
      ->allow_extra_args(false);
  add_out_option(sub, args->out, "the config's output.dir, results/run unless set; --out overrides even a --set one");
  sub->add_flag("--quiet", args->quiet, "no progress lines on stderr (the summary still prints)");
  sub->footer(kFooter);
  return {sub, [args] { return run_simulate(*args); }};
}

}  // namespace wormtune::cli
