// The exact Hessian of a GaitProblem's Lagrangian, sigma f(z) + sum_r lambda_r g_r(z), as
// Ipopt's eval_h wants it: the lower triangle in a fixed pattern. Every nonlinear term of
// the problem is a smooth function of a few affine forms of z (segment lengths, their rates
// and the nodes' accelerations before the 1/h factors, F + N, the period, the stride), so
// each contributes J_u^T (d2 term / du2) J_u with the forms' constant coefficients J_u; the
// segment laws' third derivatives come from SegmentLaw::thirds. Checked against central
// differences of the analytic gradient and Jacobian in tests/test_gait_problem.cc.
#pragma once

#include <span>
#include <vector>

#include "optim/gait/gait_problem.h"

namespace wormtune {

class GaitHessian {
 public:
  explicit GaitHessian(const GaitProblem& problem);
  const std::vector<int>& rows() const { return rows_; }
  const std::vector<int>& cols() const { return cols_; }
  // The values in the pattern's order, at z with objective factor sigma and multipliers lambda.
  void values(std::span<const double> z, double sigma, std::span<const double> lambda, std::span<double> out) const;

 private:
  template <class Sink>
  void terms(std::span<const double> z, double sigma, std::span<const double> lambda, Sink&& add) const;
  const GaitProblem& p_;
  std::vector<int> rows_, cols_, call_slot_;
};

}  // namespace wormtune
