// The thin edge to pagmo2 (Debian's libpagmo-dev): population methods by pagmo's names,
// each generation handed to the caller whole, so that its lambda points x S runs go to
// the shared runner at once. None of cmaes, xnes, sade takes a batch evaluator (set_bfe)
// in pagmo 2.18, so every generation runs twice: first on a copy of the algorithm (its
// random state included) whose fitness only records the points asked, which are then
// evaluated as one batch; then for real, answered from that batch. Sampling a generation
// draws on the algorithm's own random state, not on the generation's fitness values, so
// the second pass asks the same points; one it does not (none so far) is evaluated alone
// and counted in `outside_batches`.
//
// Bounds: cmaes and xnes sample without bounds and each point is folded back into the
// unit cube by reflection (x = 1.2 -> 0.8), so that points beyond a bound do not all
// become the same clipped point; pso (pagmo's generational pso_gen) and sade keep to the
// bounds themselves. Seeds come from the job (algorithm.seed); the initial population is
// the start and population - 1 points uniform in the cube from the project's Rng.
#pragma once

#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "optim/tune/nlopt_adapter.h"

namespace wormtune {

// The population methods a job may name: cmaes, xnes, pso, sade; empty if this build has
// no pagmo.
std::span<const AlgorithmInfo> pagmo_algorithms();
// Whether `name` is one of them, built in or not.
bool is_pagmo_name(const std::string& name);
bool pagmo_built();
constexpr int kPagmoMinPopulation = 7;  // sade's least; cmaes and xnes need 5

struct BatchProblem {
  std::vector<double> start;  // in [0, 1]^n
  // The fitness (lower is better, finite) at every point, in order. Throws SolverStop to
  // end the search (a budget, a time limit, a signal, a converged search): the only end.
  std::function<std::vector<double>(const std::vector<std::vector<double>>& points)> evaluate;
};

struct PopulationSettings {
  std::string algorithm;     // a pagmo_algorithms() name
  std::uint64_t seed = 1;
  int population = 0;        // 0: the default, 4 + 3 ln n but at least kPagmoMinPopulation
  double ftol_rel = 0, xtol_rel = 0;
};

struct PopulationResult {
  std::string result;               // the SolverStop's what() that ended it
  std::size_t generations = 0;
  std::size_t outside_batches = 0;  // points the second pass asked beyond its batch
};

PopulationResult solve_population(const BatchProblem& problem, const PopulationSettings& settings);

}  // namespace wormtune
