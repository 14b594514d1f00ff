// wormtune shc-analyze CONFIG: the SHC network of the config on its own (no body): its
// saddle, the Stone-Holmes prediction of the dwell, the CVODE noise-free transit and, to
// check them, the statistics of an Euler-Maruyama run of the network.
#include <cmath>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "commands.h"
#include "io/results.h"
#include "optim/analysis/shc_analysis.h"
#include "wormtune/config_yaml.h"

namespace wormtune::cli {
namespace {

struct ShcAnalyzeArgs {
  std::string config;
  std::vector<std::string> overrides;
  std::string out;
  double sim_time_s = ShcParams{}.sim_time;
};

constexpr const char* kFooter =
    R"(Analyses the controller's SHC network (eqs. 7-9, docs/model.md section 4) by itself, without
the body, and checks the analysis against a simulation of the network.

The network, from the config (controller.type is ignored):
  nodes      n = body.segments
  waves      controller.shc.waves; n / waves must be a whole number >= 4
  alpha, gamma, zeta, eps (noise on every node), threshold: controller.shc
  dt         sim.control_dt_s, the Euler-Maruyama step of the simulated run
  seed       seed

What the numbers mean (times in s, rates in 1/s):
  saddle         the equilibrium with the head-most node of each wave at a = 1 and the
                 others at 0, the one the cycle visits; its Jacobian's eigenvalues.
                 lambda_u: the largest unstable one, the rate at which the successor grows
                 out of the noise; lambda_s: the magnitude of the weakest stable one
  Stone-Holmes   passage: the mean time noise of magnitude eps takes to carry the state
                 through the saddle's neighbourhood of size delta = 0.04 (Stone & Holmes
                 1990), about (2 ln(delta/eps) + ln(4 lambda_u) - ln(1 + lambda_u/lambda_s)
                 + 0.5772) / (2 lambda_u)
  CVODE          the noise-free ODE (SUNDIALS CVODE) from the saddle, the successor at the
                 displacement the noise gives on average: escape (successor reaches delta;
                 cross-checks the passage), onset (successor crosses the threshold),
                 transit (successor reaches delta -> active node falls to delta), gap
                 (active node falls below the threshold -> successor rises above it)
  onset interval time from one node's onset (rising above the threshold) to the next
                 node's; predicted = passage + transit
  dwell          time a node spends above the threshold; predicted = interval - gap
  cycle          one node's onset to its next onset; predicted = (n / waves) x interval
  simulated      the same three, mean over an Euler-Maruyama run of the network of
                 --sim-time s at dt with the seed (statistics after the first 2 s)
  sim vs pred    (simulated - predicted) / predicted

The paper (Fig. 7) gives 0.176 s as the time a node is active (a > 0.9). In this
reconstruction the dwell above the threshold comes out about 15% shorter, while the onset
interval (cycle / 6) matches 0.176 s (docs/model.md section 4, AMBIGUOUS): both are reported.
Euler-Maruyama grows by 1 + alpha dt per step, more slowly than the ODE's exp(alpha dt):
at alpha dt = 0.2 (dt = 1 ms) its effective rate near a saddle is ln(1.2) / dt = 182 1/s
instead of 200 1/s, and the simulated times run several per cent (about 9%) longer than
the prediction; at dt = 0.1 ms they agree within about 1%.

Output: the report on stdout; with --out FILE.json also the same numbers as JSON
(written atomically: complete or absent).

Exit codes:
  0  the analysis finished
  1  another error, e.g. the JSON file could not be written or CVODE failed
  2  bad arguments or an invalid config (the message names the file and the key))";

ShcParams shc_params(const Config& config, const std::string& origin, double sim_time_s) {
  ShcParams p = shc_params_of(config);
  // The config's validation checks this only when B or C will run; the analysis always needs it.
  if (p.n % p.waves != 0 || p.n / p.waves < 4) {
    throw ConfigError(origin + ": body.segments: " + std::to_string(p.n) + " nodes with " +
                      std::to_string(p.waves) +
                      " waves (controller.shc.waves) need a whole wavelength n / waves of at "
                      "least 4 nodes");
  }
  const ShcConfig& shc = config.controller.shc;
  if (!(shc.eps > 0.0)) {
    throw ConfigError(origin +
                      ": controller.shc.eps: must be > 0 for shc-analyze (the dwell grows "
                      "like ln(1/eps)), got 0");
  }
  p.sim_time = sim_time_s;
  return p;
}

// (simulated - predicted) / predicted; NaN if either is missing.
double relative(double simulated, double predicted) {
  return (simulated - predicted) / predicted;
}

// A JSON number, or null for NaN and infinities.
nlohmann::json number(double v) {
  if (!std::isfinite(v)) return nullptr;
  return v;
}

std::string fixed(double v, int digits, double scale = 1.0) {
  if (!std::isfinite(v)) return "n/a";
  std::ostringstream s;
  s << std::fixed << std::setprecision(digits) << v * scale;
  return s.str();
}

std::string percent(double v) {
  if (!std::isfinite(v)) return "n/a";
  std::ostringstream s;
  s << std::showpos << std::fixed << std::setprecision(1) << v * 100.0 << "%";
  return s.str();
}

std::string general(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

nlohmann::json to_json(const std::string& config_file, const ShcParams& p, const ShcAnalysis& a) {
  nlohmann::json eigenvalues = nlohmann::json::array();
  for (double e : a.eigenvalues) eigenvalues.push_back(number(e));
  return {
      {"config", config_file},
      {"network",
       {{"nodes", p.n},
        {"waves", p.waves},
        {"alpha_per_s", p.alpha},
        {"gamma", p.gamma},
        {"zeta", p.zeta},
        {"eps", p.eta},
        {"threshold", p.threshold},
        {"dt_s", p.dt},
        {"alpha_dt", p.alpha * p.dt},
        {"seed", p.seed},
        {"sim_time_s", p.sim_time},
        {"transient_s", p.transient},
        {"neighbourhood_delta", p.neighbourhood}}},
      {"saddle",
       {{"eigenvalues_per_s", eigenvalues},
        {"lambda_u_per_s", number(a.lambda_u)},
        {"lambda_s_per_s", number(a.lambda_s)}}},
      {"stone_holmes_passage_s", number(a.passage_s)},
      {"cvode",
       {{"escape_s", number(a.escape_s)},
        {"onset_s", number(a.onset_s)},
        {"transit_s", number(a.transit_s)},
        {"gap_s", number(a.gap_s)}}},
      {"predicted",
       {{"dwell_above_threshold_s", number(a.predicted_above_s)},
        {"onset_interval_s", number(a.predicted_interval_s)},
        {"cycle_s", number(a.predicted_cycle_s)}}},
      {"simulated",
       {{"dwell_above_threshold_s", number(a.sim_above_s)},
        {"onset_interval_s", number(a.sim_interval_s)},
        {"cycle_s", number(a.sim_cycle_s)},
        {"intervals", a.sim_intervals}}},
      {"relative_difference",  // (simulated - predicted) / predicted
       {{"dwell_above_threshold", number(relative(a.sim_above_s, a.predicted_above_s))},
        {"onset_interval", number(relative(a.sim_interval_s, a.predicted_interval_s))},
        {"cycle", number(relative(a.sim_cycle_s, a.predicted_cycle_s))}}},
  };
}

void print_report(std::ostream& out, const std::string& config_file, const ShcParams& p,
                  const ShcAnalysis& a) {
  out << "SHC network of " << config_file << "\n"
      << "  " << p.n << " nodes, " << p.waves << " waves, seed " << p.seed
      << "\n  alpha " << general(p.alpha) << " 1/s, gamma " << general(p.gamma) << ", zeta "
      << general(p.zeta) << ", eps " << general(p.eta) << ", threshold " << general(p.threshold)
      << "\n"
      << "  dt " << general(p.dt * 1e3) << " ms (alpha dt = " << general(p.alpha * p.dt)
      << ")\n\n";

  out << "saddle (head-most node of each wave at 1)\n  eigenvalues";
  for (double e : a.eigenvalues) out << " " << fixed(e, 1);
  out << " 1/s\n"
      << "  lambda_u    " << fixed(a.lambda_u, 1) << " 1/s (leading unstable)\n"
      << "  lambda_s    " << fixed(a.lambda_s, 1) << " 1/s (weakest stable)\n\n";

  out << "Stone-Holmes passage through the delta = " << general(p.neighbourhood)
      << " neighbourhood  " << fixed(a.passage_s, 5) << " s\n"
      << "CVODE, noise-free transit\n"
      << "  escape   " << fixed(a.escape_s, 5) << " s  saddle -> successor reaches delta\n"
      << "  onset    " << fixed(a.onset_s, 5) << " s  saddle -> successor above threshold\n"
      << "  transit  " << fixed(a.transit_s, 5)
      << " s  successor reaches delta -> active node falls to delta\n"
      << "  gap      " << fixed(a.gap_s, 5)
      << " s  active node below threshold -> successor above\n\n";

  out << "                          predicted   simulated   sim vs pred\n";
  const auto row = [&out](const char* name, double predicted, double simulated) {
    const auto seconds = [](double v) { return std::isfinite(v) ? fixed(v, 5) + " s" : "n/a"; };
    out << "  " << std::left << std::setw(22) << name << std::right << std::setw(11)
        << seconds(predicted) << std::setw(12) << seconds(simulated) << std::setw(13)
        << percent(relative(simulated, predicted)) << "\n";
  };
  row("dwell above threshold", a.predicted_above_s, a.sim_above_s);
  row("onset interval", a.predicted_interval_s, a.sim_interval_s);
  row("cycle", a.predicted_cycle_s, a.sim_cycle_s);
  out << "  simulated: Euler-Maruyama, " << general(p.sim_time) << " s, means over "
      << a.sim_intervals << " onset intervals after the first " << general(p.transient)
      << " s\n\n"
      << "note: Euler-Maruyama at alpha*dt = 0.2 grows more slowly than the ODE, so the "
         "simulation runs longer by several per cent at dt = 1 ms (here alpha*dt = "
      << general(p.alpha * p.dt) << ": effective rate ln(1 + alpha dt)/dt = "
      << fixed(std::log1p(p.alpha * p.dt) / p.dt, 1) << " 1/s against alpha = "
      << general(p.alpha) << " 1/s)\n";
}

int run_shc_analyze(const ShcAnalyzeArgs& args) {
  const Config config = load_config(args.config, args.overrides);
  const ShcParams params = shc_params(config, args.config, args.sim_time_s);
  const ShcAnalysis analysis = analyze_shc(params);
  print_report(std::cout, args.config, params, analysis);
  if (!args.out.empty()) {
    write_atomic(args.out, to_json(args.config, params, analysis).dump(2) + "\n");
    std::cout << "results  " << args.out << "\n";
  }
  return kExitOk;
}

}  // namespace

Command add_shc_analyze_command(CLI::App& app) {
  auto args = std::make_shared<ShcAnalyzeArgs>();
  CLI::App* sub = app.add_subcommand(
      "shc-analyze", "analyse the SHC network: saddle, Stone-Holmes dwell, CVODE transit, SDE check");
  sub->add_option("CONFIG", args->config, "the YAML config file the network is taken from")
      ->required()
      ->check(CLI::ExistingFile);
  sub->add_option("--set", args->overrides,
                  "override a config key, its value read as YAML (controller.shc.eps=1e-9); "
                  "repeatable")
      ->type_name("KEY=VALUE")
      ->allow_extra_args(false);
  sub->add_option("--out", args->out, "also write the numbers as JSON to this file")
      ->type_name("FILE.json");
  const double transient = ShcParams{}.transient;
  sub->add_option("--sim-time", args->sim_time_s,
                  "length of the simulated (SDE) run, s; must exceed the 2 s transient, at most 1e6")
      ->type_name("S")
      ->capture_default_str()
      ->check(CLI::Validator(
          [transient](std::string& value) -> std::string {
            double s = 0.0;
            // Beyond 1e6 s the step count overflows (1e16 s gave means over no intervals).
            if (!CLI::detail::lexical_cast(value, s) || !(s > transient) || !(s <= 1e6)) {
              return "must be a number of seconds in (" + general(transient) + ", 1e6], got " + value;
            }
            return {};
          },
          ""));
  sub->footer(kFooter);
  return {sub, [args] { return run_shc_analyze(*args); }};
}

}  // namespace wormtune::cli
