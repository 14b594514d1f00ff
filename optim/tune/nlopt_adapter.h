// The thin edge to NLopt: a problem on the unit cube in the project's own terms (an
// evaluation function returning the objective and the constraint values), solved by an
// algorithm named as NLopt names it. Where the algorithm takes no inequality constraints
// and the problem has some, it runs inside NLopt's augmented Lagrangian (AUGLAG). An
// exception from the evaluation stops NLopt and comes back with its own message.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

namespace wormtune {

struct AlgorithmInfo {
  const char* name;         // NLopt's: "GN_DIRECT_L"
  bool global;              // needs finite bounds, explores the whole box
  bool constraints;         // takes inequality constraints itself (else AUGLAG)
  bool needs_local;         // runs a local algorithm from its sample points (MLSL)
  const char* description;  // for --help
};

// The algorithms a job may name, global first.
std::span<const AlgorithmInfo> algorithms();
const AlgorithmInfo* find_algorithm(const std::string& name);

struct SolverSettings {
  std::string algorithm;        // an algorithms() name
  std::string local;            // the local algorithm of one that needs_local
  std::uint64_t seed = 1;       // nlopt::srand: the stochastic algorithms' sample points
  double ftol_rel = 0;          // 0: off
  double xtol_rel = 0;          // 0: off
  int max_evaluations = 100;    // NLopt's maxeval (calls, memo hits included); 0: none
  int population = 0;           // of the stochastic global ones; 0: NLopt's default
};

// Thrown by an evaluation to end the solve cleanly (a budget, a time limit, a signal).
struct SolverStop : std::runtime_error {
  using std::runtime_error::runtime_error;  // what(): the result's name, e.g. MAXEVAL_REACHED
};

struct SolverProblem {
  std::vector<double> start;  // in [0, 1]^n
  std::size_t constraints = 0;
  // f(u), writing the constraint values g(u) (feasible: g <= 0) into g; finite values only.
  std::function<double(std::span<const double> u, std::span<double> g)> evaluate;
};

struct SolverResult {
  std::string result;         // NLopt's result by name, or a SolverStop's what()
  bool auglag = false;        // whether the algorithm ran inside AUGLAG
};

// Minimises on [0, 1]^n. Throws std::invalid_argument for an unknown algorithm.
SolverResult solve(const SolverProblem& problem, const SolverSettings& settings);

}  // namespace wormtune
