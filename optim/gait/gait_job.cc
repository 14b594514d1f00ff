#include "optim/gait/gait_job.h"

#include <type_traits>

#include <algorithm>

#include <cmath>
#include <cstdio>
#include <memory>
#include <set>
#include <sstream>
#include <stdexcept>

#include <yaml-cpp/yaml.h>
#include <nlohmann/json.hpp>

#include "io/output_lock.h"
#include "io/results.h"
#include "optim/run/interrupt.h"
#include "optim/run/runner.h"
#include "optim/gait/gait_solution.h"
#include "optim/gait/gait_starts.h"
#include "optim/run/yaml_reader.h"
#include "wormtune/config_yaml.h"
#include "wormtune/metrics.h"
#include "wormtune/number_text.h"

namespace wormtune {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// Where a node is, for error messages: "file:line".
struct Where {
  std::string origin;
  std::string at(const YAML::Node& node) const {
    const YAML::Mark m = node.Mark();
    return m.is_null() ? origin : origin + ":" + std::to_string(m.line + 1);
  }
};

void only_keys(const YAML::Node& map, const std::set<std::string>& allowed, const std::string& prefix,
               const Where& w) {
  if (!map.IsMap()) throw ConfigError(w.at(map), prefix.empty() ? "(job)" : prefix, "must be a mapping");
  for (const auto& kv : map) {
    const std::string key = kv.first.as<std::string>();
    if (!allowed.count(key)) {
      std::string list;
      for (const std::string& a : allowed) list += (list.empty() ? "" : ", ") + a;
      throw ConfigError(w.at(kv.first), prefix.empty() ? key : prefix + "." + key,
                        "unknown key" + did_you_mean(key, {allowed.begin(), allowed.end()}) + " (known: " + list + ")");
    }
  }
}

template <class T>
void read(const YAML::Node& map, const std::string& key, const std::string& prefix, const Where& w, T& out) {
  const YAML::Node node = map[key];
  if (!node) return;
  const std::string dotted = prefix.empty() ? key : prefix + "." + key;
  try {
    out = node.as<T>();
  } catch (const YAML::Exception&) {
    throw ConfigError(w.at(node), dotted, "wrong type");
  }
  // .nan and .inf parse as doubles: no key of a job takes them.
  const auto finite = [&](double v) {
    if (!std::isfinite(v)) throw ConfigError(w.at(node), dotted, "must be a finite number");
  };
  if constexpr (std::is_floating_point_v<T>) finite(out);
  if constexpr (std::is_same_v<T, std::vector<double>>) std::for_each(out.begin(), out.end(), finite);
}

void require(bool ok, const YAML::Node& node, const std::string& key, const Where& w, const std::string& problem) {
  if (!ok) throw ConfigError(w.at(node), key, problem);
}

const char* objective_name(GaitObjective o) {
  switch (o) {
    case GaitObjective::max_speed: return "max_speed";
    case GaitObjective::min_positive_work: return "min_positive_work";
    case GaitObjective::min_force_squared: return "min_force_squared";
  }
  return "?";
}

}  // namespace

const char* gait_job_reference() {
  return R"(A job file (YAML; every key optional unless marked):
  name: paper_095Hz            results/gait/<name>/ (unless --out; letters, digits, '_' and
                               '-'); default: the job file's name less .yaml
  model:                       the body, friction, contact rules and the replay's time step,
    body: {...}                  as config keys of 'wormtune simulate' (docs/configuration.md,
    friction: {...}              reference); the pipe is straight, of radius pipe_radius_m
    contact: {...}
    sim: {dt_max_s: 0.001, ...}
  pipe_radius_m: 0.038
  schedule: {per_wave: 6, anchors: 1, overlap: 1}
                               segments per wave, anchored segments per wave, knot intervals
                               a new anchor lands before the old lifts off
  knots: 60                    knots per period (>= 3 per phase)
  points_per_interval: 2       collocation points per knot interval: the equations of motion,
                               friction and margins hold at each (1: at the knots only; the
                               friction between them then exceeds the cone)
  bounds: {length_min_m: 0.010, length_max_m: 0.070, force_min_N: -80, force_max_N: 50}
  margins: {friction_fraction: 1.0, normal_min_N: 0}
                               anchors use at most friction_fraction of mu_s N, and press with
                               at least normal_min_N while fully landed
  frequency: {Hz: 0.95, free: false, min_Hz: 0.2, max_Hz: 5}
                               fixed at Hz, or free in [min_Hz, max_Hz] starting at Hz
  objective: max_speed         or min_positive_work (positive actuator work per metre), or
                               min_force_squared (integral of sum F^2 dt per metre)
  speed_mps: 0.159             the required speed of a min_* objective
  sweep: {speeds_mps: [0.05, 0.1, 0.15]}
                               a min_* gait at each speed: the speed/effort Pareto front; each
                               speed also starts from the last one's solution (warm)
  starts: {perturbed: 0, controller_A: false}
                               solve also from this many deterministic perturbations of the
                               kinematic start, and from a simulated cycle of controller A; the
                               best is kept, gait.json lists every start and the spread
  replay: {periods: 5, samples_per_period: 0}
                               open-loop replay length; force table rows per period (0: one
                               per control period)
  ipopt: {tolerance: 1e-8, max_iterations: 3000, linear_solver: mumps, print_level: 0, progress_s: 1,
          hessian: exact}
                               progress_s: a progress line (iteration, objective, primal and
                               dual infeasibility, time) at most this often (0: every iteration);
                               hessian: exact (optim/gait/gait_hessian.h) or limited-memory (L-BFGS
                               with SR1 updates: about 3 to 9 times the iterations)
  run_time_limit_s: 600        under mpirun, the seconds a replay or controller A's cycle may
                               take: one past it is abandoned and the job ends
                               (--run-time-limit overrides it; docs/cluster.md))";
}

namespace {

const std::vector<std::string> kJobKeys = {"name",      "model",     "pipe_radius_m", "schedule", "knots",
                                           "points_per_interval", "bounds", "margins", "frequency", "objective",
                                           "speed_mps", "sweep",     "starts",        "replay",   "ipopt",
                                           "run_time_limit_s"};

// `root` is not const: a missing key's node must still give its (null) mark.
GaitJob read_job(YAML::Node root, const std::string& origin, const std::string& name) {
  const Where w{origin};
  GaitJob job;
  job.name = name;
  only_keys(root, {kJobKeys.begin(), kJobKeys.end()}, "", w);
  // The name is a directory under results/gait/: a plain name, as a plan's or a scenario's
  // is (not "..", which wrote into results/, nor a null, which read as "null").
  if (root["name"]) job.name = YamlReader("", origin).read_name(root["name"], "name");
  require(!job.name.empty() && job.name != "." && job.name != ".." && job.name.find('/') == std::string::npos,
          root["name"], "name", w, "must be a non-empty directory name");
  if (const YAML::Node m = root["model"]) {
    only_keys(m, {"body", "friction", "contact", "sim"}, "model", w);
    YAML::Emitter out;
    out << m;
    job.model = parse_config(out.c_str(), w.at(m) + " (model)");
  }
  GaitSpec& s = job.spec;
  read(root, "pipe_radius_m", "", w, s.radius_m);
  const double l0 = job.model.body.link_length_m;
  require(s.radius_m > 0 && s.radius_m < l0, root["pipe_radius_m"], "pipe_radius_m", w,
          "must be in (0, l0): the rhombus must reach the wall");
  s.schedule.n = job.model.body.segments;
  if (const YAML::Node n = root["schedule"]) {
    only_keys(n, {"per_wave", "anchors", "overlap"}, "schedule", w);
    read(n, "per_wave", "schedule", w, s.schedule.per_wave);
    read(n, "anchors", "schedule", w, s.schedule.anchors);
    read(n, "overlap", "schedule", w, s.schedule.overlap);
  }
  read(root, "knots", "", w, s.schedule.knots);
  read(root, "points_per_interval", "", w, s.points_per_interval);
  require(s.points_per_interval >= 1 && s.points_per_interval <= 8, root["points_per_interval"],
          "points_per_interval", w, "must be in [1, 8]");
  const ContactSchedule& cs = s.schedule;
  require(cs.per_wave >= 3 && cs.per_wave <= cs.n, root["schedule"], "schedule.per_wave", w,
          "must be in [3, body.segments]");
  require(cs.anchors >= 1 && cs.anchors <= cs.per_wave - 2, root["schedule"], "schedule.anchors", w,
          "must be in [1, per_wave - 2]");
  require(cs.knots >= 3 * cs.per_wave && cs.knots <= 2000, root["knots"], "knots", w,
          "must be in [3 per_wave, 2000] (at least three knot intervals per phase)");
  require(cs.overlap >= 0 && cs.overlap < cs.knots / cs.per_wave - 1, root["schedule"], "schedule.overlap", w,
          "must be >= 0 and shorter than a phase less one knot interval");
  if (const YAML::Node b = root["bounds"]) {
    only_keys(b, {"length_min_m", "length_max_m", "force_min_N", "force_max_N"}, "bounds", w);
    read(b, "length_min_m", "bounds", w, s.length_min_m);
    read(b, "length_max_m", "bounds", w, s.length_max_m);
    read(b, "force_min_N", "bounds", w, s.force_min_N);
    read(b, "force_max_N", "bounds", w, s.force_max_N);
  }
  const double lc = contact_length(l0, s.radius_m);
  // A narrow pipe against the default bounds is the radius's fault, not a key never set.
  if (!(root["bounds"] && root["bounds"]["length_max_m"]))
    require(s.length_max_m > lc, root["pipe_radius_m"], "pipe_radius_m", w,
            "in this pipe a segment touches the wall at lc = " + std::to_string(lc) +
                " m, beyond the default bounds.length_max_m = " + std::to_string(s.length_max_m) +
                " m: set bounds.length_max_m in (lc, 2 l0), or a wider pipe");
  require(s.length_min_m > 0 && s.length_min_m <= lc, root["bounds"], "bounds.length_min_m", w,
          "must be in (0, lc], lc = " + std::to_string(lc) + " m, the length at which a segment touches the wall");
  require(s.length_max_m > lc && s.length_max_m < 2 * l0, root["bounds"], "bounds.length_max_m", w,
          "must be in (lc, 2 l0), lc = " + std::to_string(lc) + " m");
  require(s.force_min_N < s.force_max_N, root["bounds"], "bounds.force_min_N", w, "must be below force_max_N");
  if (const YAML::Node m = root["margins"]) {
    only_keys(m, {"friction_fraction", "normal_min_N"}, "margins", w);
    read(m, "friction_fraction", "margins", w, s.friction_fraction);
    read(m, "normal_min_N", "margins", w, s.normal_min_N);
  }
  require(s.friction_fraction > 0 && s.friction_fraction <= 1, root["margins"], "margins.friction_fraction", w,
          "must be in (0, 1]");
  require(s.normal_min_N >= 0 && s.normal_min_N <= 1e5, root["margins"], "margins.normal_min_N", w,
          "must be in [0, 1e5] N");
  double hz = 0.95, min_hz = 0.2, max_hz = 5.0;
  if (const YAML::Node f = root["frequency"]) {
    only_keys(f, {"Hz", "free", "min_Hz", "max_Hz"}, "frequency", w);
    read(f, "Hz", "frequency", w, hz);
    read(f, "free", "frequency", w, s.period_free);
    read(f, "min_Hz", "frequency", w, min_hz);
    read(f, "max_Hz", "frequency", w, max_hz);
  }
  // A gait period of 20 ms (50 Hz) is still 20 control periods of the replay at 1 ms; one
  // of 100 s (0.01 Hz) is no travelling wave a worm robot makes.
  const auto in_range = [](double f) { return f >= 0.01 && f <= 50.0; };
  require(in_range(hz) && in_range(min_hz) && in_range(max_hz) && min_hz < max_hz &&
              (!s.period_free || (hz >= min_hz && hz <= max_hz)),
          root["frequency"], "frequency", w,
          "needs 0.01 <= min_Hz < max_Hz <= 50, Hz in [0.01, 50], and Hz between them when free");
  s.period_s = 1.0 / hz;
  s.period_min_s = 1.0 / max_hz;
  s.period_max_s = 1.0 / min_hz;
  std::string objective = "max_speed";
  read(root, "objective", "", w, objective);
  if (objective == "max_speed") s.objective = GaitObjective::max_speed;
  else if (objective == "min_positive_work") s.objective = GaitObjective::min_positive_work;
  else if (objective == "min_force_squared") s.objective = GaitObjective::min_force_squared;
  else throw ConfigError(w.at(root["objective"]), "objective", "must be max_speed, min_positive_work or min_force_squared");
  read(root, "speed_mps", "", w, s.speed_required_mps);
  if (const YAML::Node sw = root["sweep"]) {
    only_keys(sw, {"speeds_mps"}, "sweep", w);
    read(sw, "speeds_mps", "sweep", w, job.sweep_speeds_mps);
    require(!job.sweep_speeds_mps.empty(), sw, "sweep.speeds_mps", w, "must list at least one speed");
    for (double v : job.sweep_speeds_mps) require(v > 0 && v <= 10, sw, "sweep.speeds_mps", w, "speeds must be in (0, 10] m/s");
    const std::set<double> distinct(job.sweep_speeds_mps.begin(), job.sweep_speeds_mps.end());
    require(distinct.size() == job.sweep_speeds_mps.size(), sw, "sweep.speeds_mps", w, "speeds must be distinct");
    require(s.objective != GaitObjective::max_speed, root["objective"], "objective", w,
            "a sweep needs min_positive_work or min_force_squared");
  }
  require(s.speed_required_mps <= 10, root["speed_mps"], "speed_mps", w, "must be at most 10 m/s");
  // Without speed_mps the objective asks for it: blamed on the objective (a --set of it names
  // itself, through blame_set), else on speed_mps.
  const bool speed_given = static_cast<bool>(root["speed_mps"]);
  require(s.objective == GaitObjective::max_speed ? !speed_given : (s.speed_required_mps > 0 || root["sweep"]),
          speed_given ? root["speed_mps"] : root["objective"], speed_given ? "speed_mps" : "objective", w,
          "a min_* objective needs speed_mps > 0 (or a sweep); max_speed takes none");
  if (const YAML::Node st = root["starts"]) {
    only_keys(st, {"perturbed", "controller_A"}, "starts", w);
    read(st, "perturbed", "starts", w, job.perturbed_starts);
    read(st, "controller_A", "starts", w, job.controller_start);
  }
  require(job.perturbed_starts >= 0 && job.perturbed_starts <= 100, root["starts"], "starts.perturbed", w,
          "must be in [0, 100]");
  if (const YAML::Node r = root["replay"]) {
    only_keys(r, {"periods", "samples_per_period"}, "replay", w);
    read(r, "periods", "replay", w, job.replay_periods);
    read(r, "samples_per_period", "replay", w, job.samples_per_period);
  }
  require(job.replay_periods >= 1 && job.replay_periods <= 1000, root["replay"], "replay.periods", w, "must be in [1, 1000]");
  require(job.samples_per_period >= 0 && job.samples_per_period <= 100000, root["replay"],
          "replay.samples_per_period", w, "must be in [0, 100000]");
  if (const YAML::Node ip = root["ipopt"]) {
    only_keys(ip, {"tolerance", "max_iterations", "linear_solver", "print_level", "progress_s", "hessian"}, "ipopt", w);
    read(ip, "progress_s", "ipopt", w, job.ipopt.progress_every_s);
    std::string hessian = "exact";
    read(ip, "hessian", "ipopt", w, hessian);
    require(hessian == "exact" || hessian == "limited-memory", ip["hessian"], "ipopt.hessian", w,
            "must be exact or limited-memory");
    job.ipopt.exact_hessian = hessian == "exact";
    read(ip, "tolerance", "ipopt", w, job.ipopt.tolerance);
    read(ip, "max_iterations", "ipopt", w, job.ipopt.max_iterations);
    read(ip, "linear_solver", "ipopt", w, job.ipopt.linear_solver);
    require(job.ipopt.linear_solver == "mumps", ip["linear_solver"], "ipopt.linear_solver", w,
            "must be mumps, the linear solver Debian's Ipopt has (ma27, ma57 and the other HSL solvers need "
            "the HSL library)");
    read(ip, "print_level", "ipopt", w, job.ipopt.print_level);
  }
  require(job.ipopt.tolerance > 0 && job.ipopt.max_iterations >= 0 && job.ipopt.print_level >= 0 &&
              job.ipopt.print_level <= 12 && job.ipopt.progress_every_s >= 0,
          root["ipopt"], "ipopt", w,
          "needs tolerance > 0, max_iterations >= 0, print_level in [0, 12], progress_s >= 0");
  if (root["run_time_limit_s"]) job.run_time_limit_s = YamlReader("", origin).read_run_time_limit(root["run_time_limit_s"]);
  // The replay's pipe: straight, of the gait's radius, long enough never to end.
  job.model.pipe = PipeConfig{};
  job.model.pipe.radius_m = s.radius_m;
  job.model.pipe.length_m = 1e6;
  return job;
}

}  // namespace

GaitJob parse_gait_job(const std::string& yaml, const std::string& origin, const std::vector<std::string>& sets,
                       const std::string& name) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml);
  } catch (const YAML::ParserException& e) {
    throw ConfigError(origin + ":" + std::to_string(e.mark.line + 1), "(job)", yaml_problem(e));
  }
  if (root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
  try {
    if (root.IsMap()) {
      for (const std::string& set : sets) apply_set(root, set, origin, kJobKeys);
    }
    return read_job(root, origin, name);
  } catch (const ConfigError& e) {
    throw blame_set(e, sets, origin, "model.");
  }
}

GaitJob load_gait_job(const fs::path& file, const std::vector<std::string>& sets) {
  return parse_gait_job(read_input(file, "job file"), file.string(), sets, file.stem().string());
}

namespace {

std::string gait_csv(const std::vector<GaitSample>& samples) {
  std::ostringstream out;
  const std::size_t n = samples.front().F.size();
  out << "t_s";
  for (std::size_t i = 1; i <= n; ++i) out << ",l" << i << "_m";
  for (std::size_t j = 0; j <= n; ++j) out << ",x" << j << "_m";
  for (const char* f : {"F", "N", "T"})
    for (std::size_t i = 1; i <= n; ++i) out << "," << f << i << "_N";
  for (std::size_t i = 1; i <= n; ++i) out << ",contact" << i;
  out << "\n";
  char buf[32];
  auto put = [&](double v) {
    std::snprintf(buf, sizeof buf, ",%.17g", v);
    out << buf;
  };
  for (const GaitSample& s : samples) {
    std::snprintf(buf, sizeof buf, "%.17g", s.t);
    out << buf;
    for (double v : s.length) put(v);
    for (double v : s.x) put(v);
    for (const auto* f : {&s.F, &s.N, &s.T})
      for (double v : *f) put(v);
    for (char c : s.contact) out << "," << int(c);
    out << "\n";
  }
  return out.str();
}

using Progress = std::function<void(const std::string&)>;

// A simulation of the job (a replay, controller A's cycle) through the shared runner: under
// mpirun another rank may simulate it and hand back its whole record, bit for bit, so
// every file is the one process's. The Ipopt solves stay here (docs/cluster.md).
std::shared_ptr<const Run> simulate_on_runner(const Config& config, const std::string& title) {
  const RunOutcome outcome =
      run_all({{.name = title, .title = title, .config = config, .keep_run = true}}, {.jobs = 1, .write_files = false, .progress = {}, .simulate = {}})
          .front();
  if (!outcome.run) throw std::runtime_error(title + ": " + outcome.summary.value("reason", "did not run"));
  return outcome.run;  // shared: the record is not copied
}

// The problem solved from every start the job names (and first from `warm`, a neighbour's
// solution, with its multipliers): the best solution (the least objective of those that
// succeeded, else the first start's), every start's record and their spread.
struct Solved {
  IpoptResult best;
  json starts, spread;
  std::string chosen;
  json seconds;  // each start's Ipopt wall time, by its name (timing.json, not gait.json)
};

Solved solve_from_starts(const GaitJob& job, const GaitProblem& problem, const IpoptResult* warm,
                         const std::string& label, const Progress& progress) {
  std::vector<std::pair<std::string, std::vector<double>>> starts;
  if (warm != nullptr) starts.push_back({"neighbour", warm->z});
  starts.push_back({"kinematic", problem.initial_guess()});
  for (int s = 1; s <= job.perturbed_starts; ++s)
    starts.push_back({"perturbed_" + std::to_string(s), perturbed_start(problem, static_cast<std::uint64_t>(s))});
  Solved out{{}, json::array(), json::object(), "", json::object()};
  SimulatedStart simulated;
  if (job.controller_start) {
    simulated = simulated_start(problem, job.model,
                                [&](const Config& c) { return *simulate_on_runner(c, label + " controller A start"); });
  }
  if (job.controller_start && simulated.failure.empty()) starts.push_back({"controller_A", simulated.z});
  bool have = false;
  double lo = 0, hi = 0;
  int solved = 0;
  for (const auto& [name, z] : starts) {
    IpoptOptions options = job.ipopt;
    options.progress = [&, name = name](const IpoptProgress& p) {
      char line[256];
      std::snprintf(line, sizeof line, "  %s, start %s: iteration %d%s, objective %.8g, primal inf %.2e, dual inf %.2e, %.1f s",
                    label.c_str(), name.c_str(), p.iteration, p.restoration ? " (restoration)" : "", p.objective,
                    p.primal_infeasibility, p.dual_infeasibility, p.seconds);
      progress(line);
    };
    IpoptResult r = solve_with_ipopt(problem, options, z, name == "neighbour" ? warm : nullptr);
    stop_if_interrupted();  // Ipopt stopped at a signal: no gait.json from a cut-short solve
    const double stride = r.z[problem.stride_index()], period = r.z[problem.period_index()];
    out.seconds[name] = r.seconds;
    out.starts.push_back({{"start", name}, {"status", r.status}, {"iterations", r.iterations},
                          {"objective", r.objective}, {"speed_mps", stride / period}, {"stride_m", stride},
                          {"period_s", period}});
    if (r.succeeded) {
      lo = solved == 0 ? r.objective : std::min(lo, r.objective);
      hi = solved == 0 ? r.objective : std::max(hi, r.objective);
      ++solved;
    }
    // Better by more than round-off: equal optima keep the earlier start.
    const bool better = !have || (r.succeeded && (!out.best.succeeded ||
                                                  r.objective < out.best.objective - 1e-9 * std::max(1.0, std::abs(out.best.objective))));
    if (better) {
      out.best = std::move(r);
      out.chosen = name;
      have = true;
    }
  }
  if (!simulated.failure.empty()) out.starts.push_back({{"start", "controller_A"}, {"status", simulated.failure}});
  out.spread = {{"starts", starts.size()}, {"succeeded", solved},
                {"objective_min", solved ? json(lo) : json(nullptr)}, {"objective_max", solved ? json(hi) : json(nullptr)},
                {"objective_relative_spread", solved && lo != 0 ? json((hi - lo) / std::abs(lo)) : json(nullptr)}};
  return out;
}

// Solves one gait (from the job's starts, and `warm` if given), writes it into `dir`.
struct OneGait {
  bool solved, replayed;
  std::string line;
  json record;
  IpoptResult result;
};

OneGait solve_one(const GaitJob& job, const GaitSpec& spec, const IpoptResult* warm, const fs::path& dir,
                  const Progress& progress) {
  const Model model(job.model);
  const GaitProblem problem(model, spec);
  Solved solved = solve_from_starts(job, problem, warm, dir.filename().string(), progress);
  const IpoptResult& r = solved.best;
  const double period = r.z[problem.period_index()];
  const int samples = job.samples_per_period > 0
                          ? job.samples_per_period
                          : std::max(1, static_cast<int>(std::lround(period / job.model.sim.control_dt_s)));
  const std::vector<GaitSample> grid = sample_gait(problem, r.z, samples);
  const GaitChecks c = check_gait(problem, r.z, grid);
  const ContactSchedule& cs = spec.schedule;
  const double bound = (cs.per_wave - cs.anchors - 1) * (spec.length_max_m - problem.lc());

  Config base = job.model;
  base.output.dir = (dir / "replay").string();
  Config written = replay_config(problem, grid, base, job.replay_periods);
  // The force table in its file first, named by its absolute path: under mpirun the rank
  // that replays it parses the config as every playback's, reading the table from the
  // shared file system (then taking rank 0's numbers). The run writes the same file again.
  written.controller.playback.file = fs::absolute(dir / "replay" / "playback_forces.csv").string();
  write_atomic(written.controller.playback.file, playback_forces_csv(written.controller.playback));
  const std::shared_ptr<const Run> record = simulate_on_runner(written, dir.filename().string() + " replay");
  const Run& run = *record;
  const Summary summary = summarize(model, written, run);
  write_results(dir / "replay", written, run, summary);
  const std::vector<double> speeds = speed_per_period(run, period);
  const double replay_distance = run.ticks.com.empty() ? 0.0 : run.ticks.com.back() - run.ticks.com.front();

  json j;
  j["wormtune_version"] = version();
  j["job"] = job.name;
  j["ipopt"] = {{"status", r.status}, {"iterations", r.iterations},
                {"hessian", job.ipopt.exact_hessian ? "exact" : "limited-memory (SR1)"}};
  j["objective"] = {{"name", objective_name(spec.objective)}, {"value", r.objective}};
  // Every start's outcome, and the spread of the objective over those that succeeded: a
  // spread above the tolerance says the optimum depends on the start (local optima).
  j["start"] = solved.chosen;
  j["starts"] = solved.starts;
  j["start_spread"] = solved.spread;
  j["speed_required_mps"] = spec.speed_required_mps > 0 ? json(spec.speed_required_mps) : json(nullptr);
  j["speed_mps"] = c.speed_mps;
  j["stride_m"] = c.stride_m;
  j["period_s"] = c.period_s;
  j["frequency_Hz"] = 1.0 / c.period_s;
  j["geometric_stride_bound_m"] = bound;
  j["contact_length_m"] = problem.lc();
  j["schedule"] = {{"segments", cs.n}, {"knots", cs.knots}, {"points_per_interval", spec.points_per_interval}, {"per_wave", cs.per_wave}, {"anchors", cs.anchors},
                   {"overlap", cs.overlap}};
  j["margins"] = {{"friction_fraction", spec.friction_fraction}, {"normal_min_N", spec.normal_min_N}};
  j["peak_force_N"] = c.peak_force_N;
  j["min_force_N"] = c.min_force_N;
  j["peak_normal_force_N"] = c.peak_normal_N;
  j["min_anchor_normal_force_N"] = c.min_anchor_normal_N;
  j["worst_slip_m"] = c.worst_slip_m;
  j["worst_gap_m"] = c.worst_gap_m;
  j["worst_complementarity_Nm"] = c.worst_complementarity_Nm;
  j["worst_friction_use"] = c.worst_friction_use;
  j["worst_friction_excess_N"] = c.worst_friction_excess_N;
  j["eom_residual_collocation_N"] = c.eom_residual_points_N;
  j["eom_residual_samples_N"] = c.eom_residual_samples_N;
  j["actuator_positive_work_per_m_J"] = c.positive_work_per_m_J;
  j["actuator_net_work_per_m_J"] = c.net_work_per_m_J;
  j["force_squared_per_m_N2s_per_m"] = c.force_squared_per_m;
  // What a comparison reads: the gait never slips, so its slip loss and COT are zero.
  j["slip_loss_per_m_J"] = 0.0;
  j["cot_steady_J_per_kg_m"] = 0.0;
  j["replay"] = {{"status", summary.status},
                 {"reason", summary.reason},
                 {"periods", job.replay_periods},
                 {"speed_per_period_mps", speeds},
                 {"speed_mps", summary.speed_mps ? json(*summary.speed_mps) : json(nullptr)},
                 {"slip_loss_J", run.ledger.slip_loss_J},
                 {"actuator_work_per_m_J", replay_distance > 0 ? json(run.ledger.actuator_work_J / replay_distance) : json(nullptr)},
                 {"slip_loss_per_m_J", replay_distance > 0 ? json(run.ledger.slip_loss_J / replay_distance) : json(nullptr)},
                 {"cot_steady_J_per_kg_m", summary.cot_steady_J_per_kg_m ? json(*summary.cot_steady_J_per_kg_m) : json(nullptr)},
                 {"deviation_first_period_m", replay_deviation_m(problem, r.z, run)},
                 {"dir", "replay"}};
  write_atomic(dir / "gait.csv", gait_csv(grid));
  write_atomic(dir / "gait.json", j.dump(2) + "\n");
  // Wall times differ between runs of one job: beside the results, not in them.
  write_atomic(dir / "timing.json", json{{"ipopt_seconds", r.seconds}, {"starts_seconds", solved.seconds}}.dump(2) + "\n");

  char line[512];
  std::snprintf(line, sizeof line,
                "%s: %s (start %s), %d iterations, %.2f s; speed %.4f m/s, stride %.4f m (bound %.4f), %.3f Hz; "
                "work+ %.2f J/m; replay %s, %.4f m/s, slip %.3g J",
                dir.filename().string().c_str(), r.status.c_str(), solved.chosen.c_str(), r.iterations, r.seconds, c.speed_mps, c.stride_m, bound,
                1.0 / c.period_s, c.positive_work_per_m_J, summary.status.c_str(),
                summary.speed_mps ? *summary.speed_mps : 0.0, run.ledger.slip_loss_J);
  return {r.succeeded, run.status == RunStatus::ok, line, j, std::move(solved.best)};
}

// An unsolved gait for the terminal: "Maximum_Iterations_Exceeded (dir/gait.json)".
std::string failure(const OneGait& g, const fs::path& dir) {
  return g.result.status + " (" + (dir / "gait.json").string() + ")";
}

}  // namespace

std::vector<std::string> sweep_dir_names(const std::vector<double>& speeds_mps) {
  for (int digits = 3; digits <= 17; ++digits) {
    std::vector<std::string> names;
    for (double v : speeds_mps) {
      char name[64];
      std::snprintf(name, sizeof name, "v%.*f", digits, v);
      names.push_back(name);
    }
    if (std::set<std::string>(names.begin(), names.end()).size() == names.size()) return names;
  }
  std::vector<std::string> names;
  for (double v : speeds_mps) names.push_back(std::string("v").append(shortest(v)));
  return names;
}

GaitOutcome run_gait_job(const GaitJob& job, const fs::path& dir, const std::function<void(const std::string&)>& progress) {
  const OutputLock lock(dir, "gait");
  prepare_output_dir(dir);
  GaitOutcome outcome;
  if (job.sweep_speeds_mps.empty()) {
    const OneGait g = solve_one(job, job.spec, nullptr, dir, progress);
    outcome = {g.solved, g.replayed, {g.line}, {}};
    if (!g.solved) outcome.failed.push_back(failure(g, dir));
    progress(g.line);
    return outcome;
  }
  json front = json::array();
  IpoptResult last;  // each speed starts also from the last one's solution, if it succeeded
  const std::vector<std::string> names = sweep_dir_names(job.sweep_speeds_mps);
  for (std::size_t k = 0; k < names.size(); ++k) {
    const double v = job.sweep_speeds_mps[k];
    const std::string& name = names[k];
    GaitSpec spec = job.spec;
    spec.speed_required_mps = v;
    OneGait g = solve_one(job, spec, last.succeeded ? &last : nullptr, dir / name, progress);
    if (g.solved) last = std::move(g.result);
    outcome.solved = outcome.solved && g.solved;
    if (!g.solved) outcome.failed.push_back(failure(g, dir / name));
    outcome.replayed = outcome.replayed && g.replayed;
    outcome.lines.push_back(g.line);
    progress(g.line);
    front.push_back({{"dir", name}, {"speed_mps", g.record["speed_mps"]}, {"status", g.record["ipopt"]["status"]},
                     {"start", g.record["start"]}, {"start_spread", g.record["start_spread"]},
                     {"actuator_positive_work_per_m_J", g.record["actuator_positive_work_per_m_J"]},
                     {"force_squared_per_m_N2s_per_m", g.record["force_squared_per_m_N2s_per_m"]},
                     {"frequency_Hz", g.record["frequency_Hz"]},
                     {"replay_speed_mps", g.record["replay"]["speed_mps"]}});
    // After every speed: an interrupted sweep keeps the front it has.
    write_atomic(dir / "pareto.json", json{{"objective", objective_name(job.spec.objective)}, {"front", front}}.dump(2) + "\n");
  }
  return outcome;
}

}  // namespace wormtune
