// Hands a GaitProblem to Ipopt (Debian's coinor-libipopt-dev) and returns what it found.
// Thin: every number comes from the problem; this file only translates calls.
#pragma once

#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "optim/gait/gait_problem.h"

namespace wormtune {

// One line of a long solve's progress (Ipopt's intermediate callback).
struct IpoptProgress {
  int iteration;
  double objective, primal_infeasibility, dual_infeasibility;  // as Ipopt reports them
  double seconds;    // since the solve began
  bool restoration;  // in Ipopt's feasibility restoration phase
};

struct IpoptOptions {
  double tolerance = 1e-8;          // Ipopt's tol (scaled NLP error)
  double constraint_tolerance = 1e-9;  // constr_viol_tol, in the constraints' units (N, m)
  int max_iterations = 3000;
  std::string linear_solver = "mumps";
  bool exact_hessian = true;        // GaitHessian; else L-BFGS with SR1 updates
  int print_level = 0;              // Ipopt's own output (0: none)
  std::vector<std::pair<std::string, std::string>> extra;  // any other Ipopt option, by name
  // Called at the first iteration and then at most once per progress_every_s (none if null).
  std::function<void(const IpoptProgress&)> progress;
  double progress_every_s = 1.0;
};

struct IpoptResult {
  std::string status;               // Ipopt's ApplicationReturnStatus by name, e.g. Solve_Succeeded
  bool succeeded = false;           // Solve_Succeeded or Solved_To_Acceptable_Level
  int iterations = 0;
  double seconds = 0;               // wall time of the solve
  double objective = 0;
  std::vector<double> z;            // the last iterate (the solution if succeeded)
  std::vector<double> z_lower, z_upper, lambda;  // its bound and constraint multipliers
};

// From `start`; with `warm` (a solution of a problem of the same structure, e.g. the next
// speed of a sweep) also from its multipliers, Ipopt's warm start with a small barrier.
IpoptResult solve_with_ipopt(const GaitProblem& problem, const IpoptOptions& options,
                             const std::vector<double>& start, const IpoptResult* warm = nullptr);

}  // namespace wormtune
