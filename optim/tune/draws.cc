#include "optim/tune/draws.h"

#include <algorithm>
#include <iomanip>
#include <sstream>

#include "io/results.h"
#include "wormtune/config_yaml.h"
#include "wormtune/pipe.h"

namespace wormtune {
namespace {

namespace fs = std::filesystem;

constexpr double kStep_m = 0.005;

// Four digits, for reading: a feature's place to the millimetre, its radius to 0.01 mm.
std::string brief(double x) {
  std::ostringstream s;
  s << std::setprecision(4) << x;
  return s.str();
}

// Where a profile is sampled: every 5 mm over each feature and at its ends, and the pipe's
// ends; the profile is straight between (a table's, sampled every 5 mm throughout, is not).
std::vector<double> samples(const PipeConfig& pipe) {
  std::vector<double> x = {0.0, pipe.length_m};
  const auto every_step = [&](double from, double to) {
    for (int i = 0; from + i * kStep_m < to; ++i) x.push_back(from + i * kStep_m);
    x.push_back(to);
  };
  if (!pipe.table.empty()) every_step(0, pipe.length_m);
  for (const Narrowing& n : pipe.narrowings) every_step(n.start_m, n.start_m + n.length_m);
  std::erase_if(x, [&](double at) { return at < 0 || at > pipe.length_m; });
  std::sort(x.begin(), x.end());
  x.erase(std::unique(x.begin(), x.end()), x.end());
  return x;
}

std::string joined(const std::vector<std::string>& cells, char separator) {
  std::string text;
  for (std::size_t i = 0; i < cells.size(); ++i) {
    if (i > 0) text += separator;
    text += cells[i];
  }
  return text;
}

// draws.csv's row of one drawn run.
std::string row(const std::string& set, const RunSpec& run, const std::string& file, const std::string& scenario,
                std::uint64_t seed) {
  const Config& c = run.config;
  const Narrowing* narrowest = nullptr;
  int narrowings = 0, widenings = 0;
  std::vector<std::string> features;
  for (const Narrowing& n : c.pipe.narrowings) {
    const bool narrower = n.min_radius_m < c.pipe.radius_m;
    (narrower ? narrowings : widenings) += 1;
    if (narrower && (narrowest == nullptr || n.min_radius_m < narrowest->min_radius_m)) narrowest = &n;
    std::string feature = brief(n.start_m);
    feature += '+';
    feature += brief(n.length_m);
    feature += '@';
    feature += brief(n.min_radius_m);
    features.push_back(std::move(feature));
  }
  std::vector<std::string> cells = {set, run.name, file, scenario, std::to_string(seed), shortest(c.pipe.length_m),
                                    shortest(c.pipe.radius_m), std::to_string(narrowings),
                                    narrowest ? shortest(narrowest->min_radius_m) : "",
                                    narrowest ? shortest(narrowest->length_m) : "", std::to_string(widenings),
                                    joined(features, ' ')};
  for (const double x : {c.friction.mu_static, c.friction.mu_kinetic, c.body.node_mass_kg, c.body.spring_K_N,
                         c.body.torsion_k_Nm_per_rad, c.body.start_m}) {
    cells.push_back(shortest(x));
  }
  return joined(cells, ',') + "\n";
}

}  // namespace

void write_draws(const fs::path& out, std::span<const DrawnSet> sets, std::span<const double> start,
                 const Config& base) {
  std::string table =
      "set,run,file,scenario,seed,length_m,radius_m,narrowings,narrowest_radius_m,narrowest_length_m,widenings,"
      "features,mu_static,mu_kinetic,node_mass_kg,spring_K_N,torsion_k_Nm_per_rad,start_m\n";
  std::string profiles = "set,draw,x_m,radius_m\n";
  bool any = false;
  for (const DrawnSet& set : sets) {
    const ObjectiveSpec& spec = set.objective->spec();
    const Objective::Runs all = set.objective->runs(start);
    const std::string folder = set.name == "tuning" ? "" : set.name + "/";
    for (std::size_t r = 0; r < all.runs.size(); ++r) {
      const Scenario& scenario = spec.scenarios[all.scenario[r]];
      if (!scenario.random) continue;
      any = true;
      const fs::path up = folder.empty() ? ".." : "../..";
      Config config = naming_copies_of(all.runs[r].config, base, up);
      const std::string& name = all.runs[r].name;
      const std::string file = folder + name + ".yaml";
      config.output.dir = (out / "draws" / folder / name).string();
      write_atomic(out / "draws" / file, "# Drawn by `wormtune tune` (scenario " + scenario.name + ", seed " +
                                             std::to_string(all.seed[r]) + ", the " + set.name +
                                             " runs) at the job's start: wormtune simulate runs it\n" + to_yaml(config));
      table += row(set.name, all.runs[r], file, scenario.name, all.seed[r]);
      const Pipe pipe(config.pipe);
      for (const double x : samples(config.pipe)) {
        profiles += set.name + "," + name + "," + shortest(x) + "," + shortest(pipe.radius(x)) + "\n";
      }
    }
  }
  if (!any) return;
  write_atomic(out / "draws" / "draws.csv", table);
  write_atomic(out / "draws" / "profiles.csv", profiles);
}

}  // namespace wormtune
