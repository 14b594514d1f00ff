// Analysis of the SHC network (eqs. 7-9) without the body: the saddles' eigenvalues, the
// Stone-Holmes prediction of the mean dwell, the noise-free transit between saddles
// (SUNDIALS CVODE) and, to check them, the dwell statistics of the SDE itself.
#pragma once

#include <Eigen/Core>
#include <cstdint>

#include "wormtune/config.h"

namespace wormtune {

struct ShcParams {
  int n = 12;              // nodes (one per segment)
  int waves = 2;           // waves per body
  double alpha = 200.0;    // growth rate, 1/s
  double gamma = 3.0;      // inhibition, eq. 8
  double zeta = 0.025;     // weak inhibition, eq. 8
  double eta = 1e-12;      // noise magnitude eps, the same on every node
  double threshold = 0.9;  // a node is active above this
  double dt = 1e-3;        // Euler-Maruyama step of the SDE run, s
  std::uint64_t seed = 1;
  double sim_time = 100.0;      // length of the SDE run, s
  double transient = 2.0;       // SDE statistics start here, s
  double neighbourhood = 0.04;  // delta: size of the saddle's neighbourhood (SHCTools' 0.04 beta)
};

struct ShcAnalysis {
  // The saddle with the head-most node of each wave at a = 1 (the one the cycle visits;
  // for one wave: node k at 1, all others 0). Real eigenvalues of the Jacobian, ascending.
  Eigen::VectorXd eigenvalues;
  double lambda_u = 0;  // leading (largest) unstable eigenvalue, 1/s
  double lambda_s = 0;  // weakest stable eigenvalue's magnitude, 1/s

  // Stone-Holmes mean passage time through the delta-neighbourhood of one saddle.
  double passage_s = 0;
  // CVODE, noise-free, started at the saddle with the successor(s) at the displacement
  // the noise gives on average (see analyze_shc):
  double escape_s = 0;   // start -> successor reaches delta (cross-check of passage_s)
  double onset_s = 0;    // start -> successor crosses the threshold
  double transit_s = 0;  // successor reaches delta -> active node falls to delta
  double gap_s = 0;      // active node falls below threshold -> successor rises above

  // Predictions: onset-to-onset interval of consecutive nodes = passage + transit; time
  // above threshold = interval - gap; cycle = wavelength * interval.
  double predicted_interval_s = 0;
  double predicted_above_s = 0;
  double predicted_cycle_s = 0;

  // The SDE (ShcNetwork) run: means over the whole run after the transient.
  double sim_interval_s = 0;
  double sim_above_s = 0;
  double sim_cycle_s = 0;
  int sim_intervals = 0;  // how many intervals the means are taken over
};

// Jacobian of eq. 7's drift f_i = a_i (alpha - (rho a)_i) at state a.
Eigen::MatrixXd lv_jacobian(const Eigen::MatrixXd& rho, double alpha, const Eigen::VectorXd& a);

// Stone & Holmes (1990) mean first passage time through a saddle's delta-neighbourhood
// with noise magnitude eps, unstable eigenvalue lambda_u and stable lambda_s (both > 0).
double stone_holmes_passage_time(double delta, double eps, double lambda_u, double lambda_s);

ShcAnalysis analyze_shc(const ShcParams& params);

// The network of a config's SHC controller (body.segments nodes, controller.shc, the
// control period as the step, the config's seed); the SDE run keeps its default length.
ShcParams shc_params_of(const Config& config);

}  // namespace wormtune
