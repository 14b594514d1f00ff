#include "optim/gait/ipopt_adapter.h"
#include "optim/run/interrupt.h"

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <memory>
#include <span>

#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>
#include <IpTNLP.hpp>

#include "optim/gait/gait_hessian.h"

namespace wormtune {

namespace {

using Ipopt::Index;
using Ipopt::Number;

const char* status_name(Ipopt::ApplicationReturnStatus s) {
  switch (s) {
    case Ipopt::Solve_Succeeded: return "Solve_Succeeded";
    case Ipopt::Solved_To_Acceptable_Level: return "Solved_To_Acceptable_Level";
    case Ipopt::Infeasible_Problem_Detected: return "Infeasible_Problem_Detected";
    case Ipopt::Search_Direction_Becomes_Too_Small: return "Search_Direction_Becomes_Too_Small";
    case Ipopt::Diverging_Iterates: return "Diverging_Iterates";
    case Ipopt::User_Requested_Stop: return "User_Requested_Stop";
    case Ipopt::Feasible_Point_Found: return "Feasible_Point_Found";
    case Ipopt::Maximum_Iterations_Exceeded: return "Maximum_Iterations_Exceeded";
    case Ipopt::Restoration_Failed: return "Restoration_Failed";
    case Ipopt::Error_In_Step_Computation: return "Error_In_Step_Computation";
    case Ipopt::Maximum_CpuTime_Exceeded: return "Maximum_CpuTime_Exceeded";
    case Ipopt::Not_Enough_Degrees_Of_Freedom: return "Not_Enough_Degrees_Of_Freedom";
    case Ipopt::Invalid_Problem_Definition: return "Invalid_Problem_Definition";
    case Ipopt::Invalid_Option: return "Invalid_Option";
    case Ipopt::Invalid_Number_Detected: return "Invalid_Number_Detected";
    case Ipopt::Unrecoverable_Exception: return "Unrecoverable_Exception";
    case Ipopt::NonIpopt_Exception_Thrown: return "NonIpopt_Exception_Thrown";
    case Ipopt::Insufficient_Memory: return "Insufficient_Memory";
    case Ipopt::Internal_Error: return "Internal_Error";
  }
  return "Unknown_Status";
}

// An option by its text: an integer, a number, else a string (Ipopt checks the type).
void set_option(Ipopt::OptionsList& list, const std::string& name, const std::string& value) {
  char* end = nullptr;
  const long i = std::strtol(value.c_str(), &end, 10);
  if (!value.empty() && *end == '\0') {
    list.SetIntegerValue(name, static_cast<Index>(i));
    return;
  }
  const double d = std::strtod(value.c_str(), &end);
  if (!value.empty() && *end == '\0') {
    list.SetNumericValue(name, d);
    return;
  }
  list.SetStringValue(name, value);
}

class GaitTnlp : public Ipopt::TNLP {
 public:
  GaitTnlp(const GaitProblem& p, const std::vector<double>& start, const IpoptResult* warm, const IpoptOptions& options,
           IpoptResult& out)
      : p_(p), start_(start), warm_(warm), options_(options), out_(out) {
    if (options.exact_hessian) hessian_ = std::make_unique<GaitHessian>(p);
  }

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac, Index& nnz_h, IndexStyleEnum& style) override {
    n = p_.variables();
    m = p_.constraints();
    nnz_jac = static_cast<Index>(p_.jacobian_rows().size());
    nnz_h = hessian_ ? static_cast<Index>(hessian_->rows().size()) : 0;
    style = C_STYLE;
    return true;
  }
  bool get_bounds_info(Index n, Number* xl, Number* xu, Index m, Number* gl, Number* gu) override {
    p_.bounds({xl, std::size_t(n)}, {xu, std::size_t(n)}, {gl, std::size_t(m)}, {gu, std::size_t(m)});
    return true;
  }
  bool get_starting_point(Index n, bool init_x, Number* x, bool init_z, Number* zl, Number* zu, Index m,
                          bool init_lambda, Number* lambda) override {
    if (init_x) std::copy(start_.begin(), start_.begin() + n, x);
    if (init_z || init_lambda) {
      if (warm_ == nullptr || warm_->z_lower.size() != std::size_t(n) || warm_->lambda.size() != std::size_t(m))
        return false;
      std::copy(warm_->z_lower.begin(), warm_->z_lower.end(), zl);
      std::copy(warm_->z_upper.begin(), warm_->z_upper.end(), zu);
      std::copy(warm_->lambda.begin(), warm_->lambda.end(), lambda);
    }
    return true;
  }
  bool eval_f(Index n, const Number* x, bool, Number& f) override {
    f = p_.objective({x, std::size_t(n)});
    return true;
  }
  bool eval_grad_f(Index n, const Number* x, bool, Number* g) override {
    p_.objective_gradient({x, std::size_t(n)}, {g, std::size_t(n)});
    return true;
  }
  bool eval_g(Index n, const Number* x, bool, Index m, Number* g) override {
    p_.constraint_values({x, std::size_t(n)}, {g, std::size_t(m)});
    return true;
  }
  bool eval_jac_g(Index n, const Number* x, bool, Index, Index nele, Index* rows, Index* cols, Number* values) override {
    if (values == nullptr) {
      std::copy(p_.jacobian_rows().begin(), p_.jacobian_rows().end(), rows);
      std::copy(p_.jacobian_cols().begin(), p_.jacobian_cols().end(), cols);
    } else {
      p_.jacobian_values({x, std::size_t(n)}, {values, std::size_t(nele)});
    }
    return true;
  }
  bool eval_h(Index n, const Number* x, bool, Number sigma, Index m, const Number* lambda, bool, Index nele,
              Index* rows, Index* cols, Number* values) override {
    if (!hessian_) return false;
    if (values == nullptr) {
      std::copy(hessian_->rows().begin(), hessian_->rows().end(), rows);
      std::copy(hessian_->cols().begin(), hessian_->cols().end(), cols);
    } else {
      hessian_->values({x, std::size_t(n)}, sigma, {lambda, std::size_t(m)}, {values, std::size_t(nele)});
    }
    return true;
  }
  bool get_scaling_parameters(Number& obj, bool& use_x, Index n, Number* x, bool& use_g, Index m,
                              Number* g) override {
    obj = 1.0;
    use_x = use_g = true;
    const std::vector<double> xs = p_.variable_scales(), gs = p_.constraint_scales();
    std::copy(xs.begin(), xs.begin() + n, x);
    std::copy(gs.begin(), gs.begin() + m, g);
    return true;
  }
  bool intermediate_callback(Ipopt::AlgorithmMode mode, Index iter, Number obj, Number inf_pr, Number inf_du,
                             Number, Number, Number, Number, Number, Index, const Ipopt::IpoptData*,
                             Ipopt::IpoptCalculatedQuantities*) override {
    if (interrupt_flag().load()) return false;  // a signal: Ipopt stops after this iteration
    if (!options_.progress) return true;
    const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
    if (reported_ && t < next_report_s_) return true;
    reported_ = true;
    next_report_s_ = t + options_.progress_every_s;
    options_.progress({static_cast<int>(iter), obj, inf_pr, inf_du, t, mode == Ipopt::RestorationPhaseMode});
    return true;
  }
  void finalize_solution(Ipopt::SolverReturn, Index n, const Number* x, const Number* zl, const Number* zu, Index m,
                         const Number*, const Number* lambda, Number obj, const Ipopt::IpoptData*,
                         Ipopt::IpoptCalculatedQuantities*) override {
    out_.z.assign(x, x + n);
    out_.z_lower.assign(zl, zl + n);
    out_.z_upper.assign(zu, zu + n);
    out_.lambda.assign(lambda, lambda + m);
    out_.objective = obj;
  }

 private:
  const GaitProblem& p_;
  const std::vector<double>& start_;
  const IpoptResult* warm_;
  const IpoptOptions& options_;
  IpoptResult& out_;
  std::unique_ptr<GaitHessian> hessian_;  // null: L-BFGS
  const std::chrono::steady_clock::time_point t0_ = std::chrono::steady_clock::now();
  bool reported_ = false;
  double next_report_s_ = 0;
};

}  // namespace

IpoptResult solve_with_ipopt(const GaitProblem& problem, const IpoptOptions& options,
                             const std::vector<double>& start, const IpoptResult* warm) {
  IpoptResult result;
  result.z = start;
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  app->Options()->SetNumericValue("tol", options.tolerance);
  app->Options()->SetNumericValue("constr_viol_tol", options.constraint_tolerance);
  app->Options()->SetIntegerValue("max_iter", options.max_iterations);
  app->Options()->SetStringValue("linear_solver", options.linear_solver);
  // MUMPS' AMD ordering: its automatic choice (METIS here) ordered the same matrix
  // differently from run to run, and the min-work iterates then differed in the 8th digit by
  // iteration 30 and ended in different local optima (179..259 iterations). AMD repeats to
  // the bit.
  app->Options()->SetIntegerValue("mumps_pivot_order", 0);
  app->Options()->SetStringValue("hessian_approximation", options.exact_hessian ? "exact" : "limited-memory");
  // SR1 rather than BFGS updates: the objective is often linear (the speed), so the
  // Lagrangian's curvature is the constraints' alone and indefinite; BFGS stalled at steps of
  // 3e-3 (300 iterations without converging on the 6-segment problem), SR1 solved it in 31.
  app->Options()->SetStringValue("limited_memory_update_type", "sr1");
  app->Options()->SetStringValue("nlp_scaling_method", "user-scaling");
  app->Options()->SetStringValue("mu_strategy", "adaptive");
  app->Options()->SetIntegerValue("print_level", options.print_level);
  app->Options()->SetStringValue("sb", "yes");  // no banner
  if (warm != nullptr) {
    // The multipliers of the neighbour's solution, and a barrier small enough not to push
    // the start back into the interior.
    app->Options()->SetStringValue("warm_start_init_point", "yes");
    app->Options()->SetNumericValue("mu_init", 1e-4);
    app->Options()->SetNumericValue("warm_start_bound_push", 1e-6);
    app->Options()->SetNumericValue("warm_start_mult_bound_push", 1e-6);
  }
  for (const auto& [name, value] : options.extra) set_option(*app->Options(), name, value);
  const auto t0 = std::chrono::steady_clock::now();
  Ipopt::ApplicationReturnStatus status = app->Initialize();
  if (status == Ipopt::Solve_Succeeded) {
    Ipopt::SmartPtr<Ipopt::TNLP> tnlp = new GaitTnlp(problem, start, warm, options, result);
    status = app->OptimizeTNLP(tnlp);
  }
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  result.status = status_name(status);
  result.succeeded = status == Ipopt::Solve_Succeeded || status == Ipopt::Solved_To_Acceptable_Level;
  if (Ipopt::IsValid(app->Statistics())) result.iterations = app->Statistics()->IterationCount();
  return result;
}

}  // namespace wormtune
