// wormtune fit-sine SOURCE: the clipped sine fitted to a controller's force, and the loop
// closed with it.
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "commands.h"
#include "optim/fit/fit_sine_job.h"
#include "optim/run/interrupt.h"
#include "plot_script.h"

namespace wormtune::cli {
namespace {

struct FitSineArgs {
  std::string source;
  std::vector<std::string> overrides;
  int segment = 6;
  std::vector<double> window;
  bool all_segments = false;
  int seeds = 0;
  std::string loss = "none";
  double loss_scale = 1.0;
  int phase_starts = 4;
  std::string out;
  bool no_plots = false;
  bool no_loop = false;
  bool keep_series = false;
  bool quiet = false;
  int jobs = default_jobs();
};

constexpr const char* kFooter =
    R"(Fits controller A's waveform (eq. 6) to one segment's actuator force by least squares
(Ceres, Levenberg-Marquardt), as the paper fitted A to controller C (section 5.1):
  F(t) = min(c, A sin(2 pi f t + phi) + b),   A > 0, f > 0.
The min is treated exactly (each sample's residual is that of its active branch); when
no sample is clipped, or the clip does not pay for its parameter (BIC), the clip is
reported inactive. Starting values come from the data (f from the upward crossings of the
mid level, A and b from the quantiles, c from the top, phi from the fundamental), with
--phase-starts starts; standard errors from ceres::Covariance scaled by the residual
variance; R^2 and RMSE. Single-threaded: the same input gives the same bits.

SOURCE is either
  a config file  simulated first (with --set), once per seed with --seeds N (1..N); the
                 fit reads every control tick's force (sim.control_dt_s apart) from the
                 runs' series.csv, or
  a run directory  that 'wormtune simulate' wrote: its config.resolved.yaml and the
                 F{i}_N columns of series.csv (at output.every_s), or of controller_trace.csv
                 where that holds them.
A force is dated by the tick that set it (a row at t holds the force set at t - control_dt).

Segments are numbered 1..n from the tail, as series.csv's F{i}_N and eq. 6's i; the
default is the paper's 6th. The default window runs from two periods after the ramp
(controller.sine.ramp_s, which the metrics use for every controller) to the end of the
shortest run. Every segment is fitted too: the phases, unwrapped along the body, give the
wave count and direction of the fitted controller A (positive: toward the tail, forward).

Files in the output directory (default results/fit-sine/<source name>; each complete or absent):
  fit.json          A, b, c, f, phi with standard errors, b/A, c/A, R^2, RMSE, the
                    window; each seed's fit and the spread over seeds; every segment's
                    fit and unwrapped phase, their spread, the wave count; the paper's
                    values; what reruns it (source, --set, seeds, options, version)
  fit_trace.csv     the fitted segment's data, fit and residual over the window (first seed)
  fit.png           a few cycles of data and fit, and the residuals (scripts/plot_fit.py;
                    not with --no-plots; without Python/matplotlib a warning)
  fitted_sine.yaml  the source config with controller A = the fit: 'wormtune simulate' runs it
  loop.json, loop.md  the closed loop: the source controller and the fitted sine in the
                    source's pipe (for the paper's narrowing pipe, in the straight one too):
                    speed, slip loss, steady and max COT, force range, beside the paper's;
                    the source once per seed, the (deterministic) fitted sine as often, its
                    k-th run starting k x 0.1 um further along (round-off spread)
  runs/             every simulated run, as 'wormtune simulate' writes it, its series
                    at every control tick (output.every_s = sim.control_dt_s: the fit
                    and the force range read every tick's force from series.csv)

The runs go on the shared runner, --jobs at once; each is a pure function of its config,
so the results are the same at any thread count. A run whose directory already holds a
summary.json written by this version for the same resolved config is not rerun ("skip,
done before"): an interrupted fit-sine resumes where it stopped, to the same bits.

Exit codes:
  0  fitted, and every run of the loop finished
  1  another error, e.g. a result file could not be written
  2  bad arguments or input: an invalid config or --set, a run directory that is not one,
     a missing F{i}_N column, NaN in the data, a constant force, a window shorter than two
     periods, a segment outside 1..n
  3  the fit failed (no usable solution, singular covariance), or a run of the loop failed
     (its summary.json says why))";

std::string pm(const Estimate& e, int digits) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(digits) << e.value << " ± " << e.se;
  return s.str();
}

std::string spread(const Spread& s, int digits) {
  std::ostringstream o;
  o << std::fixed << std::setprecision(digits) << "mean " << s.mean << " sd " << s.sd << " [" << s.min << ", " << s.max << "]";
  return o.str();
}

void print_report(const SineFitReport& r, bool all_segments) {
  const SineFit& f = r.pooled;
  std::cout << "segment " << r.segment << ", window [" << r.window[0] << ", " << r.window[1] << "] s, "
            << r.seeds.size() << " seed(s), " << f.samples << " samples\n"
            << "  A   " << pm(f.A, 3) << " N     seeds: " << spread(r.A, 3) << "   (paper 70)\n"
            << "  b   " << pm(f.b, 3) << " N     seeds: " << spread(r.b, 3) << "   (paper 7.5)\n"
            << "  c   " << (f.clip_active ? pm(f.c, 3) + " N" : std::string("inactive (no clip)"))
            << "     seeds: " << spread(r.c, 3) << "   (paper 50)\n"
            << "  f   " << pm(f.f, 5) << " Hz    seeds: " << spread(r.f, 5) << "   (paper 0.95)\n"
            << std::fixed << std::setprecision(3) << "  b/A " << f.b_over_A() << " (paper 0.10), c/A "
            << (f.clip_active ? f.c_over_A() : 0.0) << (f.clip_active ? "" : " (no clip)") << " (paper 0.70)\n"
            << "  R^2 " << std::setprecision(5) << f.r2 << ", RMSE " << std::setprecision(3) << f.rmse_N << " N\n"
            << "  waves " << r.wave.waves << " from the segments' phases ("
            << (r.wave.waves > 0 ? "toward the tail" : "toward the head") << ")\n";
  if (!all_segments) return;
  std::cout << "  segment        A N        b N        c N    phi rad  unwrapped\n";
  for (std::size_t i = 0; i < r.segments.size(); ++i) {
    const SineFit& s = r.segments[i].fit;
    std::cout << std::setw(9) << r.segments[i].segment << std::setw(11) << s.A.value << std::setw(11) << s.b.value
              << std::setw(11) << (s.clip_active ? s.c.value : 0.0) << std::setw(11) << s.phi[0].value
              << std::setw(11) << r.wave.unwrapped[i] << (s.clip_active ? "" : "  (no clip)") << "\n";
  }
  std::cout << "  over the segments: A " << spread(r.segments_A, 3) << ", b " << spread(r.segments_b, 3) << ", c "
            << spread(r.segments_c, 3) << "\n";
}

int run_fit_sine(const FitSineArgs& args) {
  catch_interrupts();
  FitSineJob job;
  job.source = args.source;
  job.overrides = args.overrides;
  for (int s = 1; s <= args.seeds; ++s) job.seeds.push_back(static_cast<std::uint64_t>(s));
  job.request.segment = args.segment;
  if (!args.window.empty()) job.request.window = std::array<double, 2>{args.window[0], args.window[1]};
  job.request.fit = {.loss = args.loss, .loss_scale_N = args.loss_scale, .phase_starts = args.phase_starts};
  job.out = args.out.empty() ? default_fit_out(args.source) : std::filesystem::path(args.out);
  job.close_loop = !args.no_loop;
  job.keep_series = args.keep_series;
  job.jobs = args.jobs;
  if (!args.quiet) job.progress = [](const std::string& line) { std::cerr << line << "\n"; };

  FitSineOutcome outcome;
  try {
    outcome = run_fit_sine(job);
  } catch (const FitInputError& e) {
    std::cerr << "error (" << to_string(e.kind()) << "): " << e.what() << "\n";
    return kExitUsage;
  } catch (const FitFailure& e) {
    std::cerr << "error: " << e.what() << "\n";
    return kExitRunFailed;
  }
  print_report(outcome.report, args.all_segments);
  if (!args.no_plots) run_plot_script("plot_fit.py", job.out.string());
  if (outcome.skipped_runs > 0)
    std::cout << outcome.skipped_runs << " run(s) done before with the same config, not rerun\n";
  std::cout << "results in " << job.out.string() << " (fit.json, fitted_sine.yaml"
            << (job.close_loop ? ", loop.md" : "") << ")\n";
  if (outcome.failed_runs > 0) {
    std::cerr << outcome.failed_runs << " run(s) of the loop failed; loop.md and their summary.json say why\n";
    return kExitRunFailed;
  }
  return kExitOk;
}

}  // namespace

Command add_fit_sine_command(CLI::App& app) {
  auto args = std::make_shared<FitSineArgs>();
  CLI::App* sub = app.add_subcommand("fit-sine", "fit controller A's clipped sine to a controller's force (Ceres)");
  sub->add_option("SOURCE", args->source, "a config file (simulated first) or a run directory")
      ->required()
      ->check(CLI::ExistingPath);
  sub->add_option("--set", args->overrides, "override a config key of a config SOURCE (KEY=VALUE as YAML); repeatable")
      ->type_name("KEY=VALUE")
      ->allow_extra_args(false);
  sub->add_option("--segment", args->segment, "the segment to fit, 1..n from the tail")->capture_default_str();
  sub->add_option("--window", args->window, "the time window T0 T1 in s (default: two periods after the ramp to the end)")
      ->expected(2)
      ->type_name("T0 T1");
  sub->add_flag("--all-segments", args->all_segments, "print every segment's fit (fit.json always has them)");
  sub->add_option("--seeds", args->seeds, "a config SOURCE's runs over seeds 1..N, pooled, with the spread over seeds")
      ->type_name("N")
      ->check(CLI::Range(1, 1000));
  sub->add_option("--loss", args->loss, "robust loss")->check(CLI::IsMember({"none", "huber", "cauchy"}))->capture_default_str();
  sub->add_option("--loss-scale", args->loss_scale, "the robust loss's scale, N")->check(CLI::PositiveNumber)->capture_default_str();
  sub->add_option("--phase-starts", args->phase_starts, "phase starts of the fit")->check(CLI::Range(1, 64))->capture_default_str();
  add_out_option(sub, args->out, "results/fit-sine/<source name>");
  sub->add_flag("--no-plots", args->no_plots, "do not run scripts/plot_fit.py");
  sub->add_flag("--no-loop", args->no_loop, "fit only: do not simulate the fitted sine");
  sub->add_flag("--keep-series", args->keep_series,
                "keep the runs' per-tick series.csv and controller_trace.csv (some 9 MB per run); by "
                "default they go once fit.json and loop.json are written");
  add_jobs_option(sub, args->jobs, "runs at once (threads); the results are the same at any count");
  sub->add_flag("--quiet", args->quiet, "no progress lines on stderr");
  sub->footer(kFooter);
  return {sub, [args] {
            if (!args->window.empty() && !(args->window[0] < args->window[1])) {
              std::cerr << "error: --window: T0 must be below T1\n";
              return static_cast<int>(kExitUsage);
            }
            return run_fit_sine(*args);
          }};
}

}  // namespace wormtune::cli
