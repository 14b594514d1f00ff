#include "optim/analysis/shc_analysis.h"

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "wormtune/shc.h"

namespace wormtune {

namespace {

constexpr double kEulerGamma = 0.57721566490153286;

ShcConfig shc_config(const ShcParams& p) {
  ShcConfig c;
  c.alpha_per_s = p.alpha;
  c.gamma = p.gamma;
  c.zeta = p.zeta;
  c.eps = p.eta;
  c.threshold = p.threshold;
  return c;
}

// ---- Stone-Holmes ---------------------------------------------------------------------
// Stone & Holmes, "Random perturbations of heteroclinic attractors", SIAM J. Appl. Math.
// 50 (1990), eq. 2.28, in the form Horchler's SHCTools evaluates it
// (stoneholmespassagetime.m, used by shc_lv_passagetime.m; github.com/horchler/SHCTools):
//   T = (1/lambda_u) Integral_0^{(delta/eps) sqrt(lambda_s)} erf(x) / (x (1 + x^2/B)) dx,
//   B = (delta/eps)^2 lambda_u.
// For small noise the integral has the closed form
//   T = (2 ln(delta/eps) + ln(4 lambda_u) - ln(1 + lambda_u/lambda_s) + gamma_E) / (2 lambda_u),
// i.e. T = E[ln(delta/|Y|)]/lambda_u with Y ~ N(0, eps^2 (1/(2 lambda_u) + 1/(2 lambda_s))),
// the unstable coordinate the noise builds up; its relative error is O(1/Z^2),
// Z = (delta/eps) sqrt(lambda_u).

double stone_holmes_closed_form(double delta, double eps, double lambda_u, double lambda_s) {
  return (2.0 * std::log(delta / eps) + std::log(4.0 * lambda_u) - std::log1p(lambda_u / lambda_s) +
          kEulerGamma) /
         (2.0 * lambda_u);
}

// The integral by Simpson's rule in u = ln x, where the integrand is smooth and O(1):
// erf(e^u) / (1 + e^{2u}/B). Below u = -30 it is < 2e-13 and is dropped.
double stone_holmes_quadrature(double delta, double eps, double lambda_u, double lambda_s) {
  const double ratio = delta / eps;
  const double b = ratio * ratio * lambda_u;
  const double u_min = -30.0;
  const double u_max = std::log(ratio * std::sqrt(lambda_s));
  if (u_max <= u_min) return 0.0;
  const int intervals = 2 * static_cast<int>(std::ceil((u_max - u_min) / 0.02));
  const double h = (u_max - u_min) / intervals;
  auto f = [b](double u) {
    const double x = std::exp(u);
    return std::erf(x) / (1.0 + x * x / b);
  };
  double sum = f(u_min) + f(u_max);
  for (int i = 1; i < intervals; ++i) sum += (i % 2 == 1 ? 4.0 : 2.0) * f(u_min + i * h);
  return sum * h / 3.0 / lambda_u;
}

// ---- The saddle -----------------------------------------------------------------------

struct SaddleSpectrum {
  Eigen::VectorXd eigenvalues;
  double lambda_u;
  double lambda_s;
};

SaddleSpectrum saddle_spectrum(const Eigen::MatrixXd& rho, double alpha,
                               const Eigen::VectorXd& saddle) {
  const Eigen::MatrixXd jac = lv_jacobian(rho, alpha, saddle);
  // The Jacobian is block triangular at a saddle (the inactive rows are diagonal), so the
  // eigenvalues are real; drop the round-off imaginary parts.
  const Eigen::EigenSolver<Eigen::MatrixXd> solver(jac, false);
  Eigen::VectorXd ev = solver.eigenvalues().real();
  std::sort(ev.begin(), ev.end());
  double lambda_u = 0.0;
  double lambda_s = -std::numeric_limits<double>::infinity();
  for (double e : ev) {
    if (e > 0.0) lambda_u = std::max(lambda_u, e);
    if (e < 0.0) lambda_s = std::max(lambda_s, e);
  }
  if (lambda_u <= 0.0 || !std::isfinite(lambda_s)) {
    throw std::runtime_error("analyze_shc: the equilibrium is not a saddle");
  }
  return {ev, lambda_u, -lambda_s};
}

// ---- CVODE transit --------------------------------------------------------------------

// The deterministic LV ODE (eq. 7 without noise) and the events timed along one transit
// from the active node k to its successor k-1.
struct TransitProblem {
  const Eigen::MatrixXd* rho;
  double alpha;
  int active;     // k
  int successor;  // k - 1
  double delta;
  double threshold;
};

enum Event { kExit, kOffset, kOnset, kEntry, kEvents };

int lv_rhs(sunrealtype /*t*/, N_Vector y, N_Vector ydot, void* data) {
  const auto& p = *static_cast<const TransitProblem*>(data);
  const sunrealtype* a = N_VGetArrayPointer(y);
  sunrealtype* f = N_VGetArrayPointer(ydot);
  const Eigen::Index n = p.rho->rows();
  for (Eigen::Index i = 0; i < n; ++i) {
    double inhibition = 0.0;
    for (Eigen::Index j = 0; j < n; ++j) inhibition += (*p.rho)(i, j) * a[j];
    f[i] = a[i] * (p.alpha - inhibition);
  }
  return 0;
}

int lv_jac(sunrealtype /*t*/, N_Vector y, N_Vector /*fy*/, SUNMatrix jac, void* data,
           N_Vector /*tmp1*/, N_Vector /*tmp2*/, N_Vector /*tmp3*/) {
  const auto& p = *static_cast<const TransitProblem*>(data);
  const Eigen::Index n = p.rho->rows();
  const Eigen::Map<const Eigen::VectorXd> a(N_VGetArrayPointer(y), n);
  const Eigen::MatrixXd j = lv_jacobian(*p.rho, p.alpha, a);
  for (Eigen::Index r = 0; r < n; ++r) {
    for (Eigen::Index c = 0; c < n; ++c) SM_ELEMENT_D(jac, r, c) = j(r, c);
  }
  return 0;
}

int transit_roots(sunrealtype /*t*/, N_Vector y, sunrealtype* g, void* data) {
  const auto& p = *static_cast<const TransitProblem*>(data);
  const sunrealtype* a = N_VGetArrayPointer(y);
  g[kExit] = a[p.successor] - p.delta;       // leaves the saddle's neighbourhood
  g[kOffset] = a[p.active] - p.threshold;    // active node turns inactive
  g[kOnset] = a[p.successor] - p.threshold;  // successor turns active
  g[kEntry] = a[p.active] - p.delta;         // enters the successor's neighbourhood
  return 0;
}

void check(int flag, const char* what) {
  if (flag < 0) {
    throw std::runtime_error(std::string("analyze_shc: CVODE ") + what + " failed, flag " +
                             std::to_string(flag));
  }
}

template <typename T>
T* check_ptr(T* p, const char* what) {
  if (p == nullptr) throw std::runtime_error(std::string("analyze_shc: CVODE ") + what + " failed");
  return p;
}

// Owns the SUNDIALS objects of one integration.
class Cvode {
 public:
  Cvode(TransitProblem* problem, const Eigen::VectorXd& a0) {
    check(SUNContext_Create(nullptr, &ctx_), "SUNContext_Create");
    const auto n = static_cast<sunindextype>(a0.size());
    y_ = check_ptr(N_VNew_Serial(n, ctx_), "N_VNew_Serial");
    std::copy(a0.begin(), a0.end(), N_VGetArrayPointer(y_));
    mem_ = check_ptr(CVodeCreate(CV_BDF, ctx_), "CVodeCreate");
    check(CVodeInit(mem_, lv_rhs, 0.0, y_), "CVodeInit");
    // Relative control only: the successor starts near 1e-14 and must be tracked
    // to full relative accuracy; nodes at exactly 0 stay there (the ODE keeps a_i = 0).
    check(CVodeSStolerances(mem_, 1e-10, 1e-30), "CVodeSStolerances");
    check(CVodeSetUserData(mem_, problem), "CVodeSetUserData");
    mat_ = check_ptr(SUNDenseMatrix(n, n, ctx_), "SUNDenseMatrix");
    ls_ = check_ptr(SUNLinSol_Dense(y_, mat_, ctx_), "SUNLinSol_Dense");
    check(CVodeSetLinearSolver(mem_, ls_, mat_), "CVodeSetLinearSolver");
    check(CVodeSetJacFn(mem_, lv_jac), "CVodeSetJacFn");
    check(CVodeSetMaxNumSteps(mem_, 100000), "CVodeSetMaxNumSteps");
    check(CVodeRootInit(mem_, kEvents, transit_roots), "CVodeRootInit");
    std::array<int, kEvents> direction{};
    direction[kExit] = 1;
    direction[kOffset] = -1;
    direction[kOnset] = 1;
    direction[kEntry] = -1;
    check(CVodeSetRootDirection(mem_, direction.data()), "CVodeSetRootDirection");
  }
  Cvode(const Cvode&) = delete;
  Cvode& operator=(const Cvode&) = delete;
  ~Cvode() {
    CVodeFree(&mem_);
    SUNLinSolFree(ls_);
    SUNMatDestroy(mat_);
    N_VDestroy(y_);
    SUNContext_Free(&ctx_);
  }

  // Integrates until every event has happened once; returns their first times.
  std::array<double, kEvents> event_times(double t_max) {
    std::array<double, kEvents> time;
    time.fill(std::numeric_limits<double>::quiet_NaN());
    std::array<int, kEvents> found{};
    sunrealtype t = 0.0;
    auto pending = [&time] {
      return std::any_of(time.begin(), time.end(), [](double x) { return std::isnan(x); });
    };
    while (pending()) {
      const int flag = CVode(mem_, t_max, y_, &t, CV_NORMAL);
      check(flag, "CVode");
      if (flag != CV_ROOT_RETURN) throw std::runtime_error("analyze_shc: no transit before t_max");
      check(CVodeGetRootInfo(mem_, found.data()), "CVodeGetRootInfo");
      for (std::size_t e = 0; e < time.size(); ++e) {
        if (found[e] != 0 && std::isnan(time[e])) time[e] = t;
      }
    }
    return time;
  }

 private:
  SUNContext ctx_ = nullptr;
  N_Vector y_ = nullptr;
  void* mem_ = nullptr;
  SUNMatrix mat_ = nullptr;
  SUNLinearSolver ls_ = nullptr;
};

// The displacement of the successor from which the noise-free escape takes the
// Stone-Holmes mean time: exp(E[ln |Y|]) of the Y above, E[ln |N(0,1)|] = -(gamma_E + ln 2)/2.
double noise_equivalent_displacement(double eps, double lambda_u, double lambda_s) {
  const double sigma = eps * std::sqrt(0.5 / lambda_u + 0.5 / lambda_s);
  return sigma * std::exp(-0.5 * (kEulerGamma + std::numbers::ln2));
}

void noise_free_transit(const ShcParams& p, const Eigen::MatrixXd& rho,
                        const Eigen::VectorXd& saddle, double displacement, ShcAnalysis& out) {
  const int wavelength = p.n / p.waves;
  Eigen::VectorXd a0 = saddle;
  for (int w = 0; w < p.waves; ++w) a0(p.n - 2 - w * wavelength) = displacement;  // successors
  TransitProblem problem{&rho, p.alpha, p.n - 1, p.n - 2, p.neighbourhood, p.threshold};
  Cvode cvode(&problem, a0);
  const auto time = cvode.event_times(100.0);
  out.escape_s = time[kExit];
  out.onset_s = time[kOnset];
  out.transit_s = time[kEntry] - time[kExit];
  out.gap_s = time[kOnset] - time[kOffset];
}

// ---- The SDE --------------------------------------------------------------------------

void simulate(const ShcParams& p, ShcAnalysis& out) {
  ShcNetwork net(p.n, p.waves, shc_config(p), p.seed);
  ShcTimer timer(net);
  const std::vector<double> eta(static_cast<std::size_t>(p.n), p.eta);
  const long steps = std::lround(p.sim_time / p.dt);
  for (long s = 1; s <= steps; ++s) {
    net.step(p.dt, eta);
    timer.observe(static_cast<double>(s) * p.dt, net, p.transient);
  }
  out.sim_interval_s = timer.mean_interval_s();
  out.sim_above_s = timer.mean_above_s();
  out.sim_cycle_s = timer.mean_cycle_s();
  out.sim_intervals = static_cast<int>(timer.intervals_s().size());
}

}  // namespace

Eigen::MatrixXd lv_jacobian(const Eigen::MatrixXd& rho, double alpha, const Eigen::VectorXd& a) {
  // d f_i / d a_j = delta_ij (alpha - (rho a)_i) - a_i rho_ij
  Eigen::MatrixXd jac = -(a.asDiagonal() * rho);
  jac.diagonal().array() += alpha - (rho * a).array();
  return jac;
}

double stone_holmes_passage_time(double delta, double eps, double lambda_u, double lambda_s) {
  const double z = delta / eps * std::sqrt(lambda_u);
  // At Z = 10 the closed form's error term (about 2/(4 Z^2) in the numerator) is 0.1%.
  if (z >= 10.0) return stone_holmes_closed_form(delta, eps, lambda_u, lambda_s);
  return stone_holmes_quadrature(delta, eps, lambda_u, lambda_s);
}

ShcParams shc_params_of(const Config& config) {
  const ShcConfig& shc = config.controller.shc;
  ShcParams p;
  p.n = config.body.segments;
  p.waves = shc.waves;
  p.alpha = shc.alpha_per_s;
  p.gamma = shc.gamma;
  p.zeta = shc.zeta;
  p.eta = shc.eps;
  p.threshold = shc.threshold;
  p.dt = config.sim.control_dt_s;
  p.seed = config.seed;
  return p;
}

ShcAnalysis analyze_shc(const ShcParams& p) {
  ShcAnalysis out;
  const Eigen::MatrixXd rho = p.alpha * shc_connection_matrix(p.n, p.waves, p.gamma, p.zeta);
  // The network starts at the saddle the analysis needs (see ShcNetwork).
  const ShcNetwork fresh(p.n, p.waves, shc_config(p), p.seed);
  const Eigen::VectorXd saddle = Eigen::Map<const Eigen::VectorXd>(fresh.activation().data(), p.n);

  const SaddleSpectrum spectrum = saddle_spectrum(rho, p.alpha, saddle);
  out.eigenvalues = spectrum.eigenvalues;
  out.lambda_u = spectrum.lambda_u;
  out.lambda_s = spectrum.lambda_s;

  out.passage_s = stone_holmes_passage_time(p.neighbourhood, p.eta, out.lambda_u, out.lambda_s);
  noise_free_transit(p, rho, saddle,
                     noise_equivalent_displacement(p.eta, out.lambda_u, out.lambda_s), out);

  out.predicted_interval_s = out.passage_s + out.transit_s;
  out.predicted_above_s = out.predicted_interval_s - out.gap_s;
  out.predicted_cycle_s = (p.n / p.waves) * out.predicted_interval_s;

  simulate(p, out);
  return out;
}

}  // namespace wormtune
