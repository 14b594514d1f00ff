#include "optim/tune/nlopt_adapter.h"

#include <nlopt.hpp>

#include <array>
#include <exception>
#include <optional>

namespace wormtune {
namespace {

constexpr std::array<AlgorithmInfo, 9> kAlgorithms{{
    {"GN_DIRECT_L", true, false, false,
     "DIRECT-L: deterministic division of the box into rectangles, biased towards local search"},
    {"GN_CRS2_LM", true, false, false, "controlled random search with local mutation (seeded)"},
    {"GN_ISRES", true, true, false,
     "improved stochastic ranking evolution strategy; takes the constraints itself (seeded)"},
    {"GN_ESCH", true, false, false, "evolutionary algorithm (seeded)"},
    {"GN_MLSL_LDS", true, false, true,
     "multi-level single-linkage: local searches (algorithm.local) from low-discrepancy points"},
    {"LN_BOBYQA", false, false, false, "bound-constrained quadratic models, derivative-free"},
    {"LN_NELDERMEAD", false, false, false, "Nelder-Mead simplex"},
    {"LN_SBPLX", false, false, false, "Subplex: Nelder-Mead on subspaces"},
    {"LN_COBYLA", false, true, false, "linear approximations; takes the constraints itself"},
}};

nlopt::algorithm nlopt_id(const std::string& name) {
  static const std::array<std::pair<const char*, nlopt::algorithm>, 9> ids{{
      {"GN_DIRECT_L", nlopt::GN_DIRECT_L},
      {"GN_CRS2_LM", nlopt::GN_CRS2_LM},
      {"GN_ISRES", nlopt::GN_ISRES},
      {"GN_ESCH", nlopt::GN_ESCH},
      {"GN_MLSL_LDS", nlopt::GN_MLSL_LDS},
      {"LN_BOBYQA", nlopt::LN_BOBYQA},
      {"LN_NELDERMEAD", nlopt::LN_NELDERMEAD},
      {"LN_SBPLX", nlopt::LN_SBPLX},
      {"LN_COBYLA", nlopt::LN_COBYLA},
  }};
  for (const auto& [n, id] : ids) {
    if (name == n) return id;
  }
  throw std::invalid_argument("unknown algorithm " + name);
}

// The callbacks' shared state: the problem, the last point's constraint values (NLopt asks
// for f and each g at the same point), and why the solve stopped.
struct Callbacks {
  const SolverProblem& problem;
  std::vector<double> last_u, last_g;
  std::optional<std::string> stop;
  std::exception_ptr error;

  void at(const std::vector<double>& u, double* f) {
    std::vector<double> g(problem.constraints);
    const double value = problem.evaluate(u, g);
    if (f != nullptr) *f = value;
    last_u = u;
    last_g = std::move(g);
  }

  // Runs `body`, turning a stop or an error into NLopt's forced stop.
  template <class Body>
  double guarded(const Body& body) {
    try {
      return body();
    } catch (const SolverStop& s) {
      stop = s.what();
    } catch (...) {
      error = std::current_exception();
    }
    throw nlopt::forced_stop();
  }
};

double objective(const std::vector<double>& u, std::vector<double>&, void* data) {
  auto& c = *static_cast<Callbacks*>(data);
  return c.guarded([&] {
    double f = 0;
    c.at(u, &f);
    return f;
  });
}

struct ConstraintData {
  Callbacks* callbacks;
  std::size_t index;
};

double constraint(const std::vector<double>& u, std::vector<double>&, void* data) {
  auto& d = *static_cast<ConstraintData*>(data);
  Callbacks& c = *d.callbacks;
  return c.guarded([&] {
    if (u != c.last_u) c.at(u, nullptr);
    return c.last_g[d.index];
  });
}

// An optimiser on the unit cube with the settings' stopping rules.
nlopt::opt make(nlopt::algorithm algorithm, std::size_t n, const SolverSettings& s) {
  nlopt::opt opt(algorithm, static_cast<unsigned>(n));
  opt.set_lower_bounds(std::vector<double>(n, 0.0));
  opt.set_upper_bounds(std::vector<double>(n, 1.0));
  if (s.ftol_rel > 0) opt.set_ftol_rel(s.ftol_rel);
  if (s.xtol_rel > 0) opt.set_xtol_rel(s.xtol_rel);
  opt.set_maxeval(s.max_evaluations);
  return opt;
}

}  // namespace

std::span<const AlgorithmInfo> algorithms() { return kAlgorithms; }

const AlgorithmInfo* find_algorithm(const std::string& name) {
  for (const AlgorithmInfo& a : kAlgorithms) {
    if (name == a.name) return &a;
  }
  return nullptr;
}

SolverResult solve(const SolverProblem& problem, const SolverSettings& settings) {
  const AlgorithmInfo* info = find_algorithm(settings.algorithm);
  if (info == nullptr) throw std::invalid_argument("unknown algorithm " + settings.algorithm);
  const std::size_t n = problem.start.size();
  SolverResult out;
  out.auglag = problem.constraints > 0 && !info->constraints;

  nlopt::opt inner = make(nlopt_id(settings.algorithm), n, settings);
  if (info->needs_local) inner.set_local_optimizer(make(nlopt_id(settings.local), n, settings));
  if (settings.population > 0) inner.set_population(static_cast<unsigned>(settings.population));
  nlopt::opt opt = inner;
  if (out.auglag) {
    opt = make(nlopt::AUGLAG, n, settings);
    opt.set_local_optimizer(inner);
  }

  Callbacks callbacks{.problem = problem, .last_u = {}, .last_g = {}, .stop = {}, .error = {}};
  std::vector<ConstraintData> data(problem.constraints);
  opt.set_min_objective(objective, &callbacks);
  for (std::size_t i = 0; i < problem.constraints; ++i) {
    data[i] = {&callbacks, i};
    opt.add_inequality_constraint(constraint, &data[i], 0.0);
  }

  nlopt::srand(settings.seed);
  std::vector<double> u = problem.start;
  double f = 0;
  try {
    out.result = nlopt_result_to_string(static_cast<nlopt_result>(opt.optimize(u, f)));
  } catch (const nlopt::roundoff_limited&) {
    out.result = "ROUNDOFF_LIMITED";  // BOBYQA after converging: its points stand
  } catch (const nlopt::forced_stop&) {
    if (callbacks.error) std::rethrow_exception(callbacks.error);
    out.result = callbacks.stop.value_or("FORCED_STOP");
  }
  if (callbacks.error) std::rethrow_exception(callbacks.error);
  return out;
}

}  // namespace wormtune
