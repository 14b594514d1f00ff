#include "optim/tune/distribution.h"

#include <algorithm>
#include <cmath>

#include "wormtune/number_text.h"
#include "wormtune/rng.h"

namespace wormtune {
namespace {

using nlohmann::json;

std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

// The draw's seed: (draw_seed, the scenario's name by FNV-1a, the run's seed), mixed so
// that neighbouring seeds give unrelated streams.
std::uint64_t draw_seed_of(std::uint64_t draw_seed, const std::string& name, std::uint64_t seed) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (unsigned char c : name) h = (h ^ c) * 0x100000001b3ULL;
  return splitmix64(splitmix64(splitmix64(draw_seed) ^ h) ^ seed);
}

constexpr double kMaxRange = 1000;

class BlockReader {
 public:
  BlockReader(const YamlReader& r, std::string key) : r_(r), key_(std::move(key)) {}

  std::string key(const std::string& name) const { return key_ + "." + name; }

  // [lo, hi] with lo <= hi, each at least `min`.
  Range range(const YAML::Node& map, const std::string& name, const std::string& prefix, double min) const {
    const YAML::Node n = map[name];
    const std::string k = key(prefix + name);
    if (!n.IsSequence() || n.size() != 2) r_.fail(n, k, "expected a range [lo, hi]");
    const Range x = {r_.read_number(n[0], k, "a number"), r_.read_number(n[1], k, "a number")};
    if (x[0] > x[1]) r_.fail(n, k, "an inverted range: " + shortest(x[0]) + " > " + shortest(x[1]));
    if (x[0] < min) r_.fail(n, k, "expected values >= " + shortest(min) + ", got " + shortest(x[0]));
    // Every range is of lengths (m), radii (m) or friction coefficients: none beyond 1 km (a
    // drawn pipe of 1e18 m hung the draw).
    if (x[1] > kMaxRange) r_.fail(n, k, "expected values <= " + shortest(kMaxRange) + ", got " + shortest(x[1]));
    return x;
  }

  std::optional<Range> optional_range(const YAML::Node& map, const std::string& name, double min) const {
    if (!map[name]) return std::nullopt;
    return range(map, name, "", min);
  }

  double fraction(const YAML::Node& map, const std::string& name) const {
    if (!map[name]) return 0;
    const double f = r_.read_number(map[name], key(name), "a fraction in [0, 1)");
    if (!(f >= 0 && f < 1)) r_.fail(map[name], key(name), "expected a fraction in [0, 1), got " + shortest(f));
    return f;
  }

  FeatureDistribution features(const YAML::Node& map, const std::string& name, double entrance, bool widening) const {
    FeatureDistribution f;
    const YAML::Node n = map[name];
    if (!n) return f;
    const std::string prefix = name + ".";
    if (!n.IsMap()) r_.fail(n, key(name), "expected a map with count, length_m, radius_m");
    r_.check_keys(n, {"count", "length_m", "radius_m"}, key_ + "." + prefix);
    for (const char* required : {"count", "radius_m"}) {
      if (!n[required]) r_.fail(n, key(prefix + required), "missing");
    }
    const YAML::Node c = n["count"];
    if (!c.IsSequence() || c.size() != 2) r_.fail(c, key(prefix + "count"), "expected a range [lo, hi] of counts");
    for (std::size_t i = 0; i < 2; ++i) {
      const double x = r_.read_number(c[i], key(prefix + "count"), "an integer");
      if (x < 0) r_.fail(c, key(prefix + "count"), "a count below 0: " + shortest(x));
      if (x != std::floor(x) || x > 100) r_.fail(c, key(prefix + "count"), "expected integers in [0, 100], got " + shortest(x));
      f.count[i] = static_cast<int>(x);
    }
    if (f.count[0] > f.count[1]) {
      r_.fail(c, key(prefix + "count"), "an inverted range: " + std::to_string(f.count[0]) + " > " + std::to_string(f.count[1]));
    }
    if (n["length_m"]) f.length_m = range(n, "length_m", prefix, 1e-3);
    f.radius_m = range(n, "radius_m", prefix, -HUGE_VAL);
    const std::string rk = key(prefix + "radius_m");
    if (!widening && !(f.radius_m[0] > 0)) r_.fail(n["radius_m"], rk, "a narrowing's radius must be > 0, got " + shortest(f.radius_m[0]));
    if (!widening && !(f.radius_m[1] < entrance)) {
      r_.fail(n["radius_m"], rk, "a narrowing's radius must be below the entrance radius pipe.radius_m = " +
                                     shortest(entrance) + ", got " + shortest(f.radius_m[1]));
    }
    if (widening && !(f.radius_m[0] > entrance)) {
      r_.fail(n["radius_m"], rk, "a widening's radius must be above the entrance radius pipe.radius_m = " +
                                     shortest(entrance) + ", got " + shortest(f.radius_m[0]));
    }
    return f;
  }

 private:
  const YamlReader& r_;
  std::string key_;
};

json range_json(const std::optional<Range>& r) { return r ? json(*r) : json(); }

}  // namespace

Distribution read_distribution(const YamlReader& reader, const YAML::Node& node, const std::string& key,
                               const Config& scenario) {
  if (!node.IsMap()) reader.fail(node, key, "expected a map of ranges (docs/robust-tuning.md)");
  reader.check_keys(node, {"length_m", "narrowings", "widenings", "features_from_m", "features_before_end_m", "mu_static",
                           "mu_kinetic", "node_mass", "spring_K", "torsion_k", "start_m"},
                    key + ".");
  if (!scenario.pipe.table.empty()) reader.fail(node, key, "draws narrowings; the scenario's pipe is a table (pipe.table)");
  const BlockReader b(reader, key);
  Distribution d;
  d.length_m = b.optional_range(node, "length_m", 1e-3);
  d.narrowings = b.features(node, "narrowings", scenario.pipe.radius_m, false);
  d.widenings = b.features(node, "widenings", scenario.pipe.radius_m, true);
  // The defaults come from the scenario's body (before the parameters): the features begin
  // 0.12 m past the head at rest and end the farthest the COM can lag the head before the end.
  const BodyConfig& body = scenario.body;
  d.features_from_m = body.start_m + body.segments * body.initial_length_m + 0.12;
  d.features_before_end_m = body.segments * body.link_length_m;
  const std::string from_default = "the head at rest + 0.12 m", end_default = "body.segments x body.link_length_m";
  for (auto [name, value] : {std::pair{"features_from_m", &d.features_from_m}, {"features_before_end_m", &d.features_before_end_m}}) {
    if (node[name]) {
      *value = reader.read_number(node[name], b.key(name), "a distance >= 0 in m");
      if (!(*value >= 0)) reader.fail(node[name], b.key(name), "expected a distance >= 0 in m, got " + shortest(*value));
    }
  }
  if (const int most = d.narrowings.count[1] + d.widenings.count[1]; most > 0) {
    const double shortest_pipe = d.length_m ? (*d.length_m)[0] : scenario.pipe.length_m;
    const double slot = (shortest_pipe - d.features_from_m - d.features_before_end_m) / most;
    const double needs = std::max(d.narrowings.count[1] > 0 ? d.narrowings.length_m[0] : 0.0,
                                  d.widenings.count[1] > 0 ? d.widenings.length_m[0] : 0.0);
    if (!(slot >= needs)) {
      const auto which = [&](const char* name, const std::string& by_default) {
        return node[name] ? std::string(name) : std::string(name) + ", by default " + by_default;
      };
      reader.fail(node, key, std::to_string(most) + " features of at least " + shortest(needs) + " m do not fit between " +
                                 shortest(d.features_from_m) + " m (" + which("features_from_m", from_default) + ") and " +
                                 shortest(d.features_before_end_m) + " m before the end (" +
                                 which("features_before_end_m", end_default) + ") of the shortest pipe (" +
                                 shortest(shortest_pipe) + " m): fewer or shorter features, a longer pipe, or set those keys");
    }
  }
  d.mu_static = b.optional_range(node, "mu_static", 0);
  d.mu_kinetic = b.optional_range(node, "mu_kinetic", 0);
  const double lowest_static = d.mu_static ? (*d.mu_static)[0] : scenario.friction.mu_static;
  const double lowest_kinetic = d.mu_kinetic ? (*d.mu_kinetic)[0] : scenario.friction.mu_kinetic;
  if ((d.mu_static || d.mu_kinetic) && lowest_kinetic > lowest_static) {
    const char* name = d.mu_kinetic ? "mu_kinetic" : "mu_static";
    reader.fail(node[name], b.key(name), "mu_kinetic (from " + shortest(lowest_kinetic) + ") could exceed mu_static (from " +
                                             shortest(lowest_static) + "): mu_k <= mu_s must hold in every draw");
  }
  d.node_mass = b.fraction(node, "node_mass");
  d.spring_K = b.fraction(node, "spring_K");
  d.torsion_k = b.fraction(node, "torsion_k");
  d.start_m = b.optional_range(node, "start_m", -HUGE_VAL);
  return d;
}

std::vector<std::string> draw(const Distribution& d, const Config& scenario, std::uint64_t draw_seed,
                              const std::string& scenario_name, std::uint64_t seed) {
  Rng rng(draw_seed_of(draw_seed, scenario_name, seed), rng_stream::scenario_draw);
  const auto in = [&](Range r) { return r[0] + rng.uniform() * (r[1] - r[0]); };
  const auto count = [&](std::array<int, 2> c) {
    return c[0] + std::min(static_cast<int>(rng.uniform() * (c[1] - c[0] + 1)), c[1] - c[0]);
  };
  std::vector<std::string> out;
  const double length = d.length_m ? in(*d.length_m) : scenario.pipe.length_m;
  if (d.length_m) out.push_back("pipe.length_m=" + shortest(length));
  if (d.narrowings.count[1] + d.widenings.count[1] > 0) {
    std::vector<const FeatureDistribution*> kinds(static_cast<std::size_t>(count(d.narrowings.count)), &d.narrowings);
    kinds.resize(kinds.size() + static_cast<std::size_t>(count(d.widenings.count)), &d.widenings);
    for (std::size_t i = kinds.size(); i > 1; --i) {  // Fisher-Yates
      std::swap(kinds[i - 1], kinds[std::min(static_cast<std::size_t>(rng.uniform() * static_cast<double>(i)), i - 1)]);
    }
    const double slot = (length - d.features_from_m - d.features_before_end_m) / static_cast<double>(kinds.size());
    std::string list = "[";
    for (std::size_t i = 0; i < kinds.size(); ++i) {
      const double len = in({kinds[i]->length_m[0], std::min(kinds[i]->length_m[1], slot)});
      const double start = d.features_from_m + static_cast<double>(i) * slot + rng.uniform() * (slot - len);
      const double radius = in(kinds[i]->radius_m);
      list += std::string(i ? ", " : "") + "{start_m: " + shortest(start) + ", length_m: " + shortest(len) +
              ", min_radius_m: " + shortest(radius) + "}";
    }
    out.push_back("pipe.narrowings=" + list + "]");
  }
  const double mu_s = d.mu_static ? in(*d.mu_static) : scenario.friction.mu_static;
  if (d.mu_static) out.push_back("friction.mu_static=" + shortest(mu_s));
  if (d.mu_kinetic) out.push_back("friction.mu_kinetic=" + shortest(in({(*d.mu_kinetic)[0], std::min((*d.mu_kinetic)[1], mu_s)})));
  const auto scaled = [&](const char* key, double value, double f) {
    if (f > 0) out.push_back(std::string(key) + "=" + shortest(value * (1 + f * (2 * rng.uniform() - 1))));
  };
  scaled("body.node_mass_kg", scenario.body.node_mass_kg, d.node_mass);
  scaled("body.spring_K_N", scenario.body.spring_K_N, d.spring_K);
  scaled("body.torsion_k_Nm_per_rad", scenario.body.torsion_k_Nm_per_rad, d.torsion_k);
  if (d.start_m) out.push_back("body.start_m=" + shortest(scenario.body.start_m + in(*d.start_m)));
  return out;
}

json to_json(const Distribution& d) {
  const auto features = [](const FeatureDistribution& f) {
    return json{{"count", f.count}, {"length_m", f.length_m}, {"radius_m", f.radius_m}};
  };
  return {{"length_m", range_json(d.length_m)},
          {"narrowings", features(d.narrowings)},
          {"widenings", features(d.widenings)},
          {"features_from_m", d.features_from_m},
          {"features_before_end_m", d.features_before_end_m},
          {"mu_static", range_json(d.mu_static)},
          {"mu_kinetic", range_json(d.mu_kinetic)},
          {"node_mass", d.node_mass},
          {"spring_K", d.spring_K},
          {"torsion_k", d.torsion_k},
          {"start_m", range_json(d.start_m)}};
}

}  // namespace wormtune
