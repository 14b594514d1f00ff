#include "optim/tune/pagmo_adapter.h"

#include <array>
#include <cmath>
#include <stdexcept>

#include "wormtune/rng.h"

#ifdef WORMTUNE_HAVE_PAGMO
#include <map>
#include <set>

#include <pagmo/algorithm.hpp>
#include <pagmo/algorithms/cmaes.hpp>
#include <pagmo/algorithms/pso_gen.hpp>
#include <pagmo/algorithms/sade.hpp>
#include <pagmo/algorithms/xnes.hpp>
#include <pagmo/population.hpp>
#include <pagmo/problem.hpp>

#include "optim/tune/objective.h"
#endif

namespace wormtune {
namespace {

constexpr std::array<AlgorithmInfo, 4> kPagmo{{
    {"cmaes", true, false, false, "pagmo2 CMA-ES: covariance matrix adaptation; points beyond a bound reflected (seeded)"},
    {"xnes", true, false, false, "pagmo2 exponential natural evolution strategy; points beyond a bound reflected (seeded)"},
    {"pso", true, false, false, "pagmo2 particle swarm, generational (pso_gen); keeps to the bounds (seeded)"},
    {"sade", true, false, false, "pagmo2 self-adaptive differential evolution (jDE); keeps to the bounds (seeded)"},
}};

}  // namespace

bool is_pagmo_name(const std::string& name) {
  for (const AlgorithmInfo& a : kPagmo) {
    if (name == a.name) return true;
  }
  return false;
}

#ifndef WORMTUNE_HAVE_PAGMO

std::span<const AlgorithmInfo> pagmo_algorithms() { return {}; }
bool pagmo_built() { return false; }
PopulationResult solve_population(const BatchProblem&, const PopulationSettings& settings) {
  throw std::invalid_argument(settings.algorithm + " is a pagmo2 algorithm; this build has no pagmo");
}

#else

namespace {

// x folded into [0, 1] by reflection at the bounds (a triangle wave of period 2).
double reflected(double x) {
  const double m = std::fmod(std::fabs(x), 2.0);
  return m <= 1.0 ? m : 2.0 - m;
}

// What the problem's fitness does: record the points (first pass) or answer them.
struct Oracle {
  const BatchProblem* problem = nullptr;
  bool reflect = false;
  bool recording = false;
  std::vector<std::vector<double>> asked;          // first pass
  std::map<std::vector<std::uint64_t>, double> batch;  // its answers
  std::size_t outside = 0;

  std::vector<double> unit(const pagmo::vector_double& x) const {
    std::vector<double> u(x.begin(), x.end());
    for (double& c : u) c = reflect ? reflected(c) : std::clamp(c, 0.0, 1.0);
    return u;
  }

  double fitness(const pagmo::vector_double& x) {
    std::vector<double> u = unit(x);
    if (recording) {
      asked.push_back(std::move(u));
      return 0.0;
    }
    if (const auto it = batch.find(bits_of(u)); it != batch.end()) return it->second;
    ++outside;
    return problem->evaluate({u}).front();
  }
};

struct Udp {
  Oracle* oracle = nullptr;
  std::size_t n = 1;
  pagmo::vector_double fitness(const pagmo::vector_double& x) const { return {oracle->fitness(x)}; }
  std::pair<pagmo::vector_double, pagmo::vector_double> get_bounds() const {
    return {pagmo::vector_double(n, 0.0), pagmo::vector_double(n, 1.0)};
  }
};

pagmo::algorithm make(const PopulationSettings& s) {
  const auto seed = static_cast<unsigned>(s.seed);
  // One generation per evolve call, remembering the adapted state between calls.
  if (s.algorithm == "cmaes") return pagmo::algorithm{pagmo::cmaes(1, -1, -1, -1, -1, 0.3, s.ftol_rel, s.xtol_rel, true, false, seed)};
  if (s.algorithm == "xnes") return pagmo::algorithm{pagmo::xnes(1, -1, -1, -1, -1, s.ftol_rel, s.xtol_rel, true, false, seed)};
  if (s.algorithm == "pso") return pagmo::algorithm{pagmo::pso_gen(1, 0.7298, 2.05, 2.05, 0.5, 5, 2, 4, true, seed)};
  if (s.algorithm == "sade") return pagmo::algorithm{pagmo::sade(1, 2, 1, s.ftol_rel, s.xtol_rel, true, seed)};
  throw std::invalid_argument("unknown algorithm " + s.algorithm);
}

}  // namespace

std::span<const AlgorithmInfo> pagmo_algorithms() { return kPagmo; }
bool pagmo_built() { return true; }

PopulationResult solve_population(const BatchProblem& problem, const PopulationSettings& settings) {
  const std::size_t n = problem.start.size();
  const int size = settings.population > 0
                       ? settings.population
                       : std::max(kPagmoMinPopulation, 4 + static_cast<int>(std::floor(3 * std::log(static_cast<double>(n)))));
  Oracle oracle{.problem = &problem, .reflect = settings.algorithm == "cmaes" || settings.algorithm == "xnes",
                .recording = false, .asked = {}, .batch = {}, .outside = 0};
  PopulationResult out;
  try {
    // The first generation: the start and uniform points, evaluated as one batch.
    std::vector<std::vector<double>> first = {problem.start};
    Rng rng(settings.seed, rng_stream::population_start);
    while (first.size() < static_cast<std::size_t>(size)) {
      std::vector<double> u(n);
      for (double& c : u) c = rng.uniform();
      first.push_back(std::move(u));
    }
    const std::vector<double> f = problem.evaluate(first);
    pagmo::population pop{pagmo::problem{Udp{&oracle, n}}};
    for (std::size_t i = 0; i < first.size(); ++i) pop.push_back(first[i], {f[i]});
    pagmo::algorithm algorithm = make(settings);
    for (;; ++out.generations) {
      pagmo::algorithm probe = algorithm;  // its random state too
      pagmo::population probe_pop = pop;
      oracle.recording = true;
      oracle.asked.clear();
      probe_pop = probe.evolve(probe_pop);
      oracle.recording = false;
      const std::vector<double> values = problem.evaluate(oracle.asked);
      oracle.batch.clear();
      for (std::size_t i = 0; i < values.size(); ++i) oracle.batch.emplace(bits_of(oracle.asked[i]), values[i]);
      pop = algorithm.evolve(pop);
      out.outside_batches = oracle.outside;
    }
  } catch (const SolverStop& stop) {
    out.result = stop.what();
    out.outside_batches = oracle.outside;
  }
  return out;
}

#endif

}  // namespace wormtune
