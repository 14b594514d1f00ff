// wormtune bench: how fast the core runs, on the paper's setup and as the body grows.
#include <algorithm>
#include <chrono>
#include <ctime>
#include <filesystem>
#include <thread>
#include <iomanip>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "commands.h"
#include "optim/gait/gait_problem.h"
#include "optim/gait/ipopt_adapter.h"
#include "optim/tune/objective.h"
#include "optim/run/plan.h"
#include "optim/reproduce/reproduce.h"
#include "optim/fit/sine_fit.h"
#include "optim/tune/tune_job.h"
#include "wormtune/config_yaml.h"
#include "wormtune/metrics.h"
#include "wormtune/model.h"
#include "wormtune/pipe.h"
#include "wormtune/rng.h"
#include "wormtune/simulate.h"

namespace wormtune::cli {
namespace {

struct BenchArgs {
  int repeats = 3;
  double scaling_duration_s = 3.0;
  std::vector<int> sizes = {12, 24, 48, 96, 150};
  bool skip_reproduction = false;
  bool skip_objective = false;
  std::string objective_job = "configs/tune/shc_c.yaml";
  std::vector<int> narrowings = {1000, 3000, 10000};
  int batch = 1;
  std::vector<std::string> overrides;  // config keys set in every case
};

struct Timing {
  double wall_s;  // median over the repeats
  long steps;
  double sim_s;
  std::string status;
  // Per step, and the same on every run and machine: what the time is made of, for
  // comparisons on a machine whose speed drifts.
  double newton_per_step, passes_per_step;
};

Timing time_run(const Config& config, int repeats) {
  std::vector<double> walls;
  Run run;
  for (int r = 0; r < repeats; ++r) {
    SimulateOptions options;
    options.record_series = false;
    const auto start = std::chrono::steady_clock::now();
    run = simulate(config, options);
    walls.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  }
  std::sort(walls.begin(), walls.end());
  const double steps = static_cast<double>(std::max(1L, run.stats.steps));
  return {walls[walls.size() / 2], run.stats.steps, run.t_end, to_string(run.status),
          run.stats.newton_iterations / steps, run.stats.active_set_passes / steps};
}

// The paper's setup grown with the body: the same six segments per wave, and the narrowing
// pipe stretched so that a longer worm meets the obstacle at the same relative place; then
// the --set overrides, validated as any config's.
Config scaled_setup(int segments, double duration_s, const std::vector<std::string>& overrides) {
  Config c;
  c.body.segments = segments;
  const double scale = segments / 12.0;
  c.controller.sine.waves *= scale;
  c.pipe = paper_narrowing_pipe();
  c.pipe.length_m *= scale;
  for (Narrowing& nw : c.pipe.narrowings) {
    nw.start_m *= scale;
    nw.length_m *= scale;
  }
  c.sim.duration_s = duration_s;
  return overrides.empty() ? c : parse_config(to_yaml(c), "bench --set", overrides);
}

// The whole default reproduction (wormtune reproduce without plots), written to a scratch
// directory that is removed afterwards.
void time_reproduction() {
  const Plan plan = default_plan();
  const int cores = std::max(1u, std::thread::hardware_concurrency());
  std::cout << "\nreproduction: the default plan (" << expand(plan, "x").size() << " runs), no plots\n";
  for (int jobs : {1, cores}) {
    const std::filesystem::path out =
        std::filesystem::temp_directory_path() / ("wormtune-bench-" + std::to_string(jobs));
    std::filesystem::remove_all(out);
    ReproduceOptions options;
    options.out = out;
    options.jobs = jobs;
    const auto start = std::chrono::steady_clock::now();
    reproduce(plan, options);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::filesystem::remove_all(out);
    std::cout << "  " << jobs << " job" << (jobs > 1 ? "s" : " ") << "  " << std::setprecision(2) << wall << " s\n";
    if (cores == 1) break;
  }
}

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// CPU time of the whole process: on a machine shared with other jobs, the one-thread
// comparison by CPU time still holds where the wall times do not.
double process_cpu_s() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

// The fastest no-slip gait of the paper's worm at 0.95 Hz, 60 knots (configs/gait/
// paper_095Hz.yaml without its replay): the goal is under 2 s.
void time_gait() {
  const Model model{Config{}};
  const GaitProblem problem(model, GaitSpec{});
  const double cpu0 = process_cpu_s();
  const IpoptResult r = solve_with_ipopt(problem, IpoptOptions{}, problem.initial_guess());
  const double cpu = process_cpu_s() - cpu0;
  std::cout << "\ngait: 12 segments, 60 knots (" << problem.spec().points_per_interval
            << " collocation points per interval), max speed at 0.95 Hz: " << std::setprecision(2) << r.seconds
            << " s wall, " << cpu << " s CPU, " << r.iterations << " Ipopt iterations (" << r.status << "), " << problem.variables()
            << " variables, " << problem.constraints() << " constraints\n";
}

// The sine fit (fit-sine) of a 10 s trace at 1 ms: eq. 6's clipped sine with 2 N of noise,
// fitted from its data with the default phase starts and the covariance.
void time_sine_fit(int repeats) {
  const ClippedSine truth{70.0, 7.5, 50.0, 0.95, 0.3, true};
  Rng rng(1, 1000);
  std::vector<double> t, F;
  for (int k = 0; k < 10000; ++k) {
    t.push_back(2.0 + k * 1e-3);
    F.push_back(truth(t.back()) + 2.0 * rng.normal());
  }
  std::vector<double> walls, cpus;  // the CPU time too: on a shared machine the wall time drifts
  SineFit fit;
  for (int r = 0; r < std::max(repeats, 5); ++r) {
    const auto start = std::chrono::steady_clock::now();
    const double cpu0 = process_cpu_s();
    fit = fit_clipped_sine(t, F, {});
    cpus.push_back(process_cpu_s() - cpu0);
    walls.push_back(seconds_since(start));
  }
  std::cout << "\nsine fit (fit-sine): a 10 s trace at 1 ms (10000 samples), " << FitOptions{}.phase_starts
            << " phase starts and the covariance, median of " << walls.size() << "\n  "
            << std::setprecision(1) << median(walls) * 1e3 << " ms wall, " << median(cpus) * 1e3
            << " ms CPU (goal < 20 ms); A = " << std::setprecision(2)
            << fit.A.value << " ± " << fit.A.se << " N of 70\n";
}

// The objective of a tuning job at its start: evaluations per second on 1 and 2 threads,
// and what the layer (config resolution, runner, reduction) adds over bare simulate and
// summarize calls on the same runs, one after the other.
// The objective of a tuning job on a batch of points (the start, and batch - 1 points
// uniform in the cube): one evaluation at a time through NLopt's path for a batch of 1, a
// whole generation in one run_all call (as the population methods hand it) otherwise.
void time_objective(const std::string& job_file, int repeats, int batch) {
  const TuneJob job = load_tune_job(job_file);
  const ObjectiveSpec& spec = job.objective;
  std::vector<std::vector<double>> points(1);
  for (const Parameter& p : spec.parameters) points[0].push_back(to_unit(p, p.start));
  Rng rng(1, rng_stream::population_start);
  while (points.size() < static_cast<std::size_t>(batch)) {
    std::vector<double>& u = points.emplace_back(spec.parameters.size());
    for (double& c : u) c = rng.uniform();
  }
  std::vector<Config> configs;  // the runs of the batch, as the objective makes them
  const Objective shape(spec);
  for (const std::vector<double>& u : points) {
    for (const RunSpec& run : shape.runs(to_values(spec.parameters, u)).runs) configs.push_back(run.config);
  }
  std::cout << "\nobjective: " << job_file << " at its start" << (batch > 1 ? " and " + std::to_string(batch - 1) + " more points" : "")
            << ", " << configs.size() / points.size() << " runs per evaluation"
            << (batch > 1 ? ", whole batches of " + std::to_string(batch) + " evaluations" : "") << ", median of "
            << repeats << "\n";
  // The three cases take turns in every repeat, so that a drift of the machine's speed
  // (other jobs starting or ending) touches them alike.
  std::vector<double> wall[3], cpu[3];
  for (int r = 0; r < repeats; ++r) {
    for (int c = 0; c < 3; ++c) {
      ObjectiveSpec fresh = spec;  // a fresh memo: every repeat computes
      fresh.jobs = c;              // case 1: one thread, case 2: two
      const auto start = std::chrono::steady_clock::now();
      const double cpu0 = process_cpu_s();
      if (c == 0) {
        for (const Config& config : configs) {
          const Run run = simulate(config, SimulateOptions{.progress = {}, .record_series = false});
          summarize(Model(config), config, run);
        }
      } else {
        Objective(std::move(fresh)).evaluate_batch(points);
      }
      wall[c].push_back(seconds_since(start));
      cpu[c].push_back(process_cpu_s() - cpu0);
    }
  }
  const double n = static_cast<double>(points.size());
  const double t_bare = median(wall[0]), cpu_bare = median(cpu[0]);
  const double t_one = median(wall[1]), cpu_one = median(cpu[1]), t_two = median(wall[2]);
  std::cout << std::setprecision(3) << "  bare simulate + summarize, 1 thread   " << t_bare << " s (cpu " << cpu_bare
            << " s)\n"
            << "  objective, 1 thread                  " << t_one << " s = " << n / t_one << " evaluations/s (cpu "
            << cpu_one << " s), layer overhead " << std::setprecision(1) << (t_one / t_bare - 1.0) * 100 << "% wall, "
            << (cpu_one / cpu_bare - 1.0) * 100 << "% cpu\n"
            << std::setprecision(3) << "  objective, 2 threads                 " << t_two << " s = " << n / t_two
            << " evaluations/s, " << std::setprecision(2) << t_one / t_two << "x of 1 thread\n";
}

// A config whose pipe has `count` narrowings and widenings (a third) at random places, many
// of them overlapping; or all piled on one place (all of them cover [1.1, 1.2] m); or nested:
// half of them piled so, the other half short, side by side inside [1.1, 1.2] (each inside
// all the long ones). Validated as `wormtune simulate` validates it (reading the YAML
// included): the cost should grow as n log n in their number in each layout.
enum class Layout { spread, piled, nested };
double pipe_validation_s(int count, Layout layout) {
  Config c;
  Rng rng(1, 1);
  c.pipe.length_m = layout == Layout::spread ? 1.0 + 0.05 * count : 2.0;
  const int piled = layout == Layout::nested ? count / 2 : count;
  for (int i = 0; i < count; ++i) {
    const double sign = rng.uniform() < 1.0 / 3 ? -1.0 : 1.0;
    if (layout == Layout::spread) {
      const double depth = 0.002 * rng.uniform() * sign;
      c.pipe.narrowings.push_back({1.0 + 0.05 * count * rng.uniform(), 0.02 + 0.18 * rng.uniform(), c.pipe.radius_m - depth});
      continue;
    }
    const double depth = 0.5 * c.pipe.radius_m / count * rng.uniform() * sign;  // the sum stays open
    if (i < piled) {
      c.pipe.narrowings.push_back({1.0 + 0.1 * rng.uniform(), 0.2 + 0.2 * rng.uniform(), c.pipe.radius_m - depth});
    } else {
      const int short_ones = count - piled;
      c.pipe.narrowings.push_back({1.1 + 0.1 * (i - piled + 0.25) / short_ones, 0.05 / short_ones, c.pipe.radius_m - depth});
    }
  }
  const std::string yaml = to_yaml(c);
  const auto start = std::chrono::steady_clock::now();
  parse_config(yaml, "bench");
  return seconds_since(start);
}

void time_pipe_validation(const std::vector<int>& counts) {
  std::cout << "\npipe validation: a config with n raised cosines (a third widenings), read and validated; spread: "
               "at random places, some 2-3 overlapping; piled: all overlapping one place; nested: n/2 short ones "
               "side by side inside n/2 piled long ones\n"
               "         n   spread s   us per narrowing   piled s   us per narrowing   nested s   us per narrowing\n";
  for (int count : counts) {
    std::cout << std::setw(10) << count;
    for (const Layout layout : {Layout::spread, Layout::piled, Layout::nested}) {
      const double s = pipe_validation_s(count, layout);
      std::cout << std::setw(layout == Layout::piled ? 10 : 11) << std::setprecision(2) << s << std::setw(19)
                << std::setprecision(1) << s / count * 1e6;
    }
    std::cout << "\n";
  }
}

int run_bench(const BenchArgs& args) {
  std::cout << std::fixed;
  const Config paper = scaled_setup(12, 14.0, args.overrides);  // a bad --set stops here
  for (const std::string& o : args.overrides) std::cout << "every case with --set " << o << "\n";
  if (!args.overrides.empty()) std::cout << "\n";
  Timing t = time_run(paper, args.repeats);
  std::cout << "paper setup: 12 segments, sine (A), narrowing pipe, " << std::setprecision(2) << t.sim_s
            << " s simulated (" << t.status << ")\n"
            << "  wall time " << std::setprecision(1) << t.wall_s * 1e3 << " ms = " << t.wall_s / t.sim_s * 1e3
            << " ms per simulated second (" << std::setprecision(0) << t.sim_s / t.wall_s
            << "x real time), " << std::setprecision(2) << t.wall_s / t.steps * 1e6 << " us per step, "
            << t.steps << " steps, " << t.newton_per_step << " Newton iterations and " << t.passes_per_step
            << " active-set passes per step\n\n";

  std::cout << "scaling: sine (A), pipe scaled with the body, " << std::setprecision(1)
            << args.scaling_duration_s << " s simulated, median of " << args.repeats << "\n"
            << "  segments   steps   wall ms   us/step   us/step/segment   newton/step  passes/step  status\n";
  for (int n : args.sizes) {
    Timing s = time_run(scaled_setup(n, args.scaling_duration_s, args.overrides), args.repeats);
    double per_step = s.wall_s / s.steps * 1e6;
    std::cout << "  " << std::setw(8) << n << std::setw(8) << s.steps << std::setw(10) << std::setprecision(1)
              << s.wall_s * 1e3 << std::setw(10) << std::setprecision(2) << per_step << std::setw(18)
              << std::setprecision(3) << per_step / n << std::setw(14) << std::setprecision(2) << s.newton_per_step
              << std::setw(13) << s.passes_per_step << "  " << s.status << "\n";
  }
  time_pipe_validation(args.narrowings);
  time_gait();
  time_sine_fit(args.repeats);
  if (!args.skip_objective) time_objective(args.objective_job, args.repeats, args.batch);
  if (!args.skip_reproduction) time_reproduction();
  return kExitOk;
}

}  // namespace

Command add_bench_command(CLI::App& app) {
  auto args = std::make_shared<BenchArgs>();
  CLI::App* sub = app.add_subcommand("bench", "measure the simulation speed (paper setup, and scaling with n)");
  sub->add_option("--repeats", args->repeats, "runs per case; the median wall time is reported")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  sub->add_option("--duration", args->scaling_duration_s, "simulated seconds per scaling case")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  sub->add_option("--sizes", args->sizes, "segment counts of the scaling table")
      ->check(CLI::Range(3, 10000))
      ->capture_default_str();
  sub->add_option("--narrowings", args->narrowings,
                  "narrowing counts of the pipe-validation table")
      ->check(CLI::Range(1, 1000000))
      ->capture_default_str();
  sub->add_flag("--skip-reproduction", args->skip_reproduction, "leave out the timing of the whole reproduction");
  sub->add_flag("--skip-objective", args->skip_objective, "leave out the timing of the tuning objective");
  sub->add_option("--objective-job", args->objective_job, "the tuning job whose objective is timed")
      ->check(CLI::ExistingFile)
      ->capture_default_str();
  sub->add_option("--batch", args->batch,
                  "evaluations per batch: 1 times one point at a time (NLopt's path); more times whole "
                  "generations in one run_all call, as the population methods (cmaes, ...) hand them")
      ->check(CLI::Range(1, 10000))
      ->capture_default_str();
  sub->add_option("--set", args->overrides,
                  "override a config key in the paper and scaling cases, as in 'wormtune simulate' "
                  "(e.g. sim.control_dt_s=0.004); repeatable")
      ->type_name("KEY=VALUE")
      ->allow_extra_args(false);
  sub->footer(
      "Times whole runs (no time series kept, nothing written). The paper case is the 14 s\n"
      "trial of the 12-segment worm under the clipped sine in the 1.6 m narrowing pipe (it\n"
      "ends when the head leaves the pipe); the scaling cases keep six segments per wave and\n"
      "stretch that pipe with the body. Cost per step should grow linearly with the number\n"
      "of segments: us/step/segment should stay flat. Newton iterations and active-set\n"
      "passes per step are the same on every run: where the speed of the machine drifts,\n"
      "compare them. Then a config whose pipe has 1000, 3000 and 10000 narrowings\n"
      "(--narrowings), spread along it, all piled on one place, or half of them short ones\n"
      "nested inside the other half piled, read and validated: the time per narrowing\n"
      "should grow only as log n. Then the max-speed no-slip gait of\n"
      "the paper worm (wormtune gait, 60 knots, Ipopt; goal under 2 s); the sine fit of\n"
      "fit-sine on a 10 s trace at 1 ms (goal < 20 ms);\n"
      "the objective of a tuning job (--objective-job) at its start: evaluations per second\n"
      "on 1 and 2 threads, and the time the objective layer adds over bare simulate calls\n"
      "on the same runs (goals: under 3%, and 2 threads at least 1.8x of 1). Last, the whole\n"
      "default reproduction (wormtune reproduce, without plots) on 1 and on all cores (its\n"
      "own plan: --set does not apply to it).\n\n"
      "A faster setting for an optimiser is a longer control period with a step to match:\n"
      "  wormtune bench --set sim.control_dt_s=0.004 --set sim.dt_max_s=0.004 \\\n"
      "                 --set sim.event_dt_s=0.004\n"
      "(docs/measured.md has its accuracy).\n\n"
      "Exit codes:\n"
      "  0  every case ran (a case whose run failed says so in its status)\n"
      "  1  another error\n"
      "  2  bad arguments or an invalid --set (the message names the key)");
  return {sub, [args] { return run_bench(*args); }};
}

}  // namespace wormtune::cli
