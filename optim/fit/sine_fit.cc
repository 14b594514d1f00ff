// The clipped-sine fit (sine_fit.h): starting values from the data, the Ceres problem in
// centred time, the phase starts, the clip's test, the covariance.
#include "optim/fit/sine_fit.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <numbers>
#include <sstream>

#include <ceres/ceres.h>

namespace wormtune {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;
enum Shape { kA, kB, kC };  // the shared parameter block: A, b, c
enum Rate { kF, kPsi };    // each trace's block: f and its centred phase

double wrap(double phase) {  // to (-pi, pi]
  const double w = phase - kTwoPi * std::floor(phase / kTwoPi);
  return w > std::numbers::pi ? w - kTwoPi : w;
}

// The model in time centred on the trace (tc = t - t_mid, phase psi at t_mid), which keeps
// f and the phase nearly uncorrelated; with clip, the exact min's active branch.
template <typename T>
T clipped_sine(const T* shape, const T* rate, double tc, bool clip) {
  const T g = shape[kA] * sin(kTwoPi * rate[kF] * tc + rate[kPsi]) + shape[kB];
  return (clip && shape[kC] < g) ? shape[kC] : g;
}

// The residuals of a run of samples in one block (no robust loss): few calls per
// evaluation; blocks of kChunk samples keep Ceres' scratch Jets per call small (about 15%
// faster on 10^4 samples than one block for the whole trace).
constexpr std::size_t kChunk = 256;
struct TraceResidual {
  TraceView trace;
  double t_mid;
  bool clip;
  template <typename T>
  bool operator()(const T* shape, const T* rate, T* r) const {
    for (std::size_t i = 0; i < trace.t.size(); ++i)
      r[i] = clipped_sine(shape, rate, trace.t[i] - t_mid, clip) - T(trace.F[i]);
    return true;
  }
};

// One sample's residual: a robust loss acts on each residual block, so one per sample.
struct SampleResidual {
  double tc, F;
  bool clip;
  template <typename T>
  bool operator()(const T* shape, const T* rate, T* r) const {
    r[0] = clipped_sine(shape, rate, tc, clip) - T(F);
    return true;
  }
};

double t_mid(const TraceView& trace) { return 0.5 * (trace.t.front() + trace.t.back()); }

void check_options(const FitOptions& o) {
  if (o.loss != "none" && o.loss != "huber" && o.loss != "cauchy")
    throw FitInputError(FitInputError::Kind::bad_option, "unknown loss '" + o.loss + "' (none, huber or cauchy)");
  if (o.loss != "none" && !(o.loss_scale_N > 0 && std::isfinite(o.loss_scale_N)))
    throw FitInputError(FitInputError::Kind::bad_option, "the robust loss's scale must be a positive number of N");
  if (o.phase_starts < 1) throw FitInputError(FitInputError::Kind::bad_option, "phase_starts must be at least 1");
  if (!(o.frequency_start_Hz >= 0 && std::isfinite(o.frequency_start_Hz)))
    throw FitInputError(FitInputError::Kind::bad_option, "the starting frequency must be >= 0 Hz (0: from the data)");
}

ceres::LossFunction* make_loss(const FitOptions& o) {
  if (o.loss == "huber") return new ceres::HuberLoss(o.loss_scale_N);
  if (o.loss == "cauchy") return new ceres::CauchyLoss(o.loss_scale_N);
  return nullptr;
}

// The parameters of a (pooled) solve: the shared shape block, and each trace's rate block
// (its frequency and centred phase: seeds of an SHC controller run at their own rates,
// and a shared f would make their phases drift apart and shrink the common amplitude).
struct Parameters {
  std::array<double, 3> shape{};
  std::vector<std::array<double, 2>> rate;
  bool clip = true;
};

struct Solved {
  Parameters p;
  double cost = 0;
  int iterations = 0;
  std::array<double, 9> cov_shape{};          // unscaled (J^T J)^-1 blocks, row-major
  std::vector<std::array<double, 4>> cov_rate;  // each trace's 2 x 2
  bool covariance_ok = false;
};

constexpr int kProbeIterations = 1;   // a phase start's trial: one step ranks the basins
constexpr int kFullIterations = 200;

// The Ceres problem of `traces` from `start`, solved for at most `iterations`, then its
// covariance if asked (covariance_ok says whether the data determine every parameter).
Solved solve(std::span<const TraceView> traces, const Parameters& start, const FitOptions& options,
             int iterations, bool covariance) {
  Solved out{start, 0, 0, {}, {}, false};
  Parameters& p = out.p;
  ceres::Problem problem;
  ceres::LossFunction* loss = make_loss(options);  // owned by the problem, shared by its blocks
  for (std::size_t k = 0; k < traces.size(); ++k) {
    const double mid = t_mid(traces[k]);
    if (loss == nullptr) {
      for (std::size_t first = 0; first < traces[k].t.size(); first += kChunk) {
        const std::size_t n = std::min(kChunk, traces[k].t.size() - first);
        const TraceView chunk{traces[k].t.subspan(first, n), traces[k].F.subspan(first, n)};
        problem.AddResidualBlock(new ceres::AutoDiffCostFunction<TraceResidual, ceres::DYNAMIC, 3, 2>(
                                     new TraceResidual{chunk, mid, p.clip}, static_cast<int>(n)),
                                 nullptr, p.shape.data(), p.rate[k].data());
      }
    } else {
      for (std::size_t i = 0; i < traces[k].t.size(); ++i)
        problem.AddResidualBlock(new ceres::AutoDiffCostFunction<SampleResidual, 1, 3, 2>(
                                     new SampleResidual{traces[k].t[i] - mid, traces[k].F[i], p.clip}),
                                 loss, p.shape.data(), p.rate[k].data());
    }
    // f > 0, kept within an octave of where it starts (the data's crossings).
    problem.SetParameterLowerBound(p.rate[k].data(), kF, 0.5 * start.rate[k][kF]);
    problem.SetParameterUpperBound(p.rate[k].data(), kF, 2.0 * start.rate[k][kF]);
  }
  problem.SetParameterLowerBound(p.shape.data(), kA, 0.0);  // A > 0
  if (!p.clip) problem.SetManifold(p.shape.data(), new ceres::SubsetManifold(3, {kC}));

  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  so.num_threads = 1;  // one thread: the same bits every time
  so.max_num_iterations = iterations;
  so.function_tolerance = 1e-14;
  so.gradient_tolerance = 1e-14;
  so.parameter_tolerance = 1e-13;
  so.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);
  if (!summary.IsSolutionUsable()) throw FitFailure("the sine fit failed: " + summary.message);
  out.cost = summary.final_cost;
  out.iterations = static_cast<int>(summary.iterations.size());
  if (!covariance) return out;

  ceres::Covariance::Options co;
  co.algorithm_type = ceres::DENSE_SVD;
  co.num_threads = 1;
  ceres::Covariance cov(co);
  std::vector<std::pair<const double*, const double*>> blocks{{p.shape.data(), p.shape.data()}};
  for (const auto& rate : p.rate) blocks.emplace_back(rate.data(), rate.data());
  if (!cov.Compute(blocks, &problem)) return out;
  out.covariance_ok = true;
  cov.GetCovarianceBlock(p.shape.data(), p.shape.data(), out.cov_shape.data());
  out.cov_rate.resize(p.rate.size());
  for (std::size_t k = 0; k < p.rate.size(); ++k)
    cov.GetCovarianceBlock(p.rate[k].data(), p.rate[k].data(), out.cov_rate[k].data());
  return out;
}

// Sum of squared exact residuals, and how many samples sit on the clip.
struct Residuals {
  double rss = 0;
  long clipped = 0;
};
Residuals residuals(std::span<const TraceView> traces, const Parameters& p) {
  Residuals r;
  for (std::size_t k = 0; k < traces.size(); ++k) {
    const double mid = t_mid(traces[k]);
    for (std::size_t i = 0; i < traces[k].t.size(); ++i) {
      const double tc = traces[k].t[i] - mid;
      const double g = p.shape[kA] * std::sin(kTwoPi * p.rate[k][kF] * tc + p.rate[k][kPsi]) + p.shape[kB];
      if (p.clip && p.shape[kC] < g) ++r.clipped;
      const double e = clipped_sine(p.shape.data(), p.rate[k].data(), tc, p.clip) - traces[k].F[i];
      r.rss += e * e;
    }
  }
  return r;
}

void check_trace(const TraceView& trace) {
  if (trace.t.size() != trace.F.size()) throw std::invalid_argument("fit_clipped_sine: t and F differ in length");
  for (std::size_t i = 0; i < trace.t.size(); ++i) {
    if (!std::isfinite(trace.t[i]) || !std::isfinite(trace.F[i])) {
      std::ostringstream m;
      m << "the force trace has a non-finite value (NaN or infinity) at sample " << i << ", t = " << trace.t[i]
        << " s";
      throw FitInputError(FitInputError::Kind::non_finite, m.str());
    }
  }
  const auto [lo, hi] = std::minmax_element(trace.F.begin(), trace.F.end());
  if (trace.F.empty() || *hi - *lo <= 1e-9 * std::max(1.0, std::abs(*hi)))
    throw FitInputError(FitInputError::Kind::constant_force,
                        "the force is constant over the window: there is no sine to fit");
}

// Upward crossings of `level` by the running median of 5 samples (which isolated outliers
// do not move), with a hysteresis of `band` against noise, their times interpolated; the
// frequency is their count over their span.
double crossing_frequency(const TraceView& trace, double level, double band) {
  const std::size_t n = trace.F.size();
  std::vector<double> smooth(n);
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t lo = i < 2 ? 0 : i - 2, hi = std::min(n, i + 3);
    std::array<double, 5> w{};
    std::copy(trace.F.begin() + lo, trace.F.begin() + hi, w.begin());
    std::nth_element(w.begin(), w.begin() + (hi - lo) / 2, w.begin() + (hi - lo));
    smooth[i] = w[(hi - lo) / 2];
  }
  std::vector<double> up;
  bool below = false;
  for (std::size_t i = 0; i < n; ++i) {
    if (smooth[i] < level - band) below = true;
    if (below && smooth[i] > level + band) {
      std::size_t j = i;
      while (j > 0 && smooth[j - 1] >= level) --j;
      if (j > 0) {
        const double w = (level - smooth[j - 1]) / (smooth[j] - smooth[j - 1]);
        up.push_back(trace.t[j - 1] + w * (trace.t[j] - trace.t[j - 1]));
      }
      below = false;
    }
  }
  if (up.size() < 3) {
    std::ostringstream m;
    m << "the window [" << trace.t.front() << ", " << trace.t.back() << "] s holds fewer than two periods of the force ("
      << (up.empty() ? 0 : up.size() - 1) << " whole cycle" << (up.size() == 2 ? "" : "s")
      << " between upward crossings of its mid level); fit a longer window";
    throw FitInputError(FitInputError::Kind::short_window, m.str());
  }
  return static_cast<double>(up.size() - 1) / (up.back() - up.front());
}

// Starting values of one trace (its phase centred), from the sample distribution: for
// g = A sin + b, the p-quantile is b - A cos(pi p) below the clip (p = 0.05: a few outliers
// do not move it), and the median is b while less than half of the samples are clipped.
// The frequency is `frequency_start` if positive, else the crossings'.
struct Start {
  Parameters p;
  double f = 0;
};
Start start_values(const TraceView& trace, double frequency_start) {
  std::vector<double> sorted(trace.F.begin(), trace.F.end());
  std::sort(sorted.begin(), sorted.end());
  auto quantile = [&](double q) {
    const double x = q * static_cast<double>(sorted.size() - 1);
    const auto i = static_cast<std::size_t>(x);
    return i + 1 < sorted.size() ? sorted[i] + (x - i) * (sorted[i + 1] - sorted[i]) : sorted.back();
  };
  const double b = quantile(0.5);
  const double A =
      std::max((b - quantile(0.05)) / std::cos(std::numbers::pi * 0.05), 1e-6 * (sorted.back() - sorted.front()));
  // The crossings' level: midway between the 5% and 95% quantiles (the median sits high when
  // much of a cycle is clipped), with an eighth of that range as the hysteresis (C's crests
  // vary by a quarter of it).
  const double q05 = quantile(0.05), q95 = quantile(0.95);
  const double f =
      frequency_start > 0 ? frequency_start : crossing_frequency(trace, 0.5 * (q05 + q95), 0.125 * (q95 - q05));
  if ((trace.t.back() - trace.t.front()) * f < 2.0) {
    std::ostringstream m;
    m << "the window [" << trace.t.front() << ", " << trace.t.back() << "] s is shorter than two periods of "
      << f << " Hz; fit a longer window";
    throw FitInputError(FitInputError::Kind::short_window, m.str());
  }
  // The fundamental's phase: its projection on sin and cos (clipping the crests keeps it).
  const double mid = t_mid(trace);
  double s = 0, c = 0;
  for (std::size_t i = 0; i < trace.t.size(); ++i) {
    const double theta = kTwoPi * f * (trace.t[i] - mid);
    s += (trace.F[i] - b) * std::sin(theta);
    c += (trace.F[i] - b) * std::cos(theta);
  }
  return {Parameters{{A, b, sorted.back()}, {{f, std::atan2(c, s)}}, true}, f};
}

// The answer in the caller's terms: phases at t = 0 and standard errors, with
// var(phi) = var(psi) + w^2 var(f) - 2 w cov(psi, f), w = 2 pi t_mid; f is the traces'
// mean, its standard error sqrt(sum var(f_k)) / K (their covariances left out).
SineFit make_fit(std::span<const TraceView> traces, const Solved& s) {
  if (!s.covariance_ok)
    throw FitFailure("the sine fit's covariance is singular: the data do not determine every parameter");
  SineFit fit;
  for (const TraceView& t : traces) fit.samples += static_cast<long>(t.t.size());
  const Residuals r = residuals(traces, s.p);
  double mean = 0, tss = 0;
  for (const TraceView& t : traces)
    for (double F : t.F) mean += F;
  mean /= static_cast<double>(fit.samples);
  for (const TraceView& t : traces)
    for (double F : t.F) tss += (F - mean) * (F - mean);
  const double K = static_cast<double>(traces.size());
  const int p = 2 + (s.p.clip ? 1 : 0) + 2 * static_cast<int>(traces.size());
  const double dof = static_cast<double>(std::max(1L, fit.samples - p));
  const double sigma2 = 2.0 * s.cost / dof;
  auto se = [&](double var) { return std::sqrt(std::max(0.0, sigma2 * var)); };
  fit.A = {s.p.shape[kA], se(s.cov_shape[4 * kA])};
  fit.b = {s.p.shape[kB], se(s.cov_shape[4 * kB])};
  fit.clip_active = s.p.clip;
  fit.c = s.p.clip ? Estimate{s.p.shape[kC], se(s.cov_shape[4 * kC])} : Estimate{fit.A.value + fit.b.value, 0.0};
  double var_f_sum = 0;
  for (std::size_t k = 0; k < traces.size(); ++k) {
    const double w = kTwoPi * t_mid(traces[k]);
    const auto& [f, psi] = s.p.rate[k];
    const auto& cov = s.cov_rate[k];  // [var f, cov, cov, var psi]
    fit.f_trace.push_back({f, se(cov[0])});
    fit.phi.push_back({wrap(psi - w * f), se(cov[3] + w * w * cov[0] - 2.0 * w * cov[1])});
    fit.f.value += f / K;
    var_f_sum += cov[0];
  }
  fit.f.se = se(var_f_sum) / K;
  fit.clipped_samples = r.clipped;
  fit.rmse_N = std::sqrt(r.rss / static_cast<double>(fit.samples));
  fit.r2 = tss > 0 ? 1.0 - r.rss / tss : 0.0;
  fit.cost = s.cost;
  fit.iterations = s.iterations;
  return fit;
}

// The clip stays when samples sit on it and it pays for its parameter (BIC).
bool clip_pays(const Solved& clipped, const Solved& sine, long samples) {
  const double n = static_cast<double>(samples);
  return clipped.cost > 0 ? n * std::log(sine.cost / clipped.cost) > std::log(n) : sine.cost > 0;
}

Solved fit_one(const TraceView& trace, const FitOptions& options) {
  check_options(options);
  check_trace(trace);
  const Start start = start_values(trace, options.frequency_start_Hz);
  const std::span<const TraceView> one(&trace, 1);
  if (options.loss != "none") {  // a robust loss far from the answer stalls: start at least squares'
    FitOptions plain = options;
    plain.loss = "none";
    return solve(one, fit_one(trace, plain).p, options, kFullIterations, true);
  }
  // Each phase start gets one step; the best one is solved to the end.
  Solved probe;
  for (int j = 0; j < options.phase_starts; ++j) {
    Parameters p = start.p;
    p.rate[0][kPsi] += kTwoPi * j / options.phase_starts;
    Solved s = solve(one, p, options, kProbeIterations, false);
    if (j == 0 || s.cost < probe.cost) probe = std::move(s);
  }
  Solved best = solve(one, probe.p, options, kFullIterations, false);
  const Residuals r = residuals(one, best.p);
  const double rmse = std::sqrt(r.rss / static_cast<double>(trace.t.size()));
  const auto& sh = best.p.shape;
  if (r.clipped < 3 || sh[kC] > sh[kA] + sh[kB] - 3.0 * rmse) {  // is the clip worth having?
    Parameters p = best.p;
    p.clip = false;
    Solved sine = solve(one, p, options, kFullIterations, false);
    if (r.clipped < 3 || !clip_pays(best, sine, static_cast<long>(trace.t.size()))) best = std::move(sine);
  }
  Solved answer = solve(one, best.p, options, 0, true);  // the covariance at the answer
  answer.iterations = best.iterations;
  return answer;
}

}  // namespace

const char* to_string(FitInputError::Kind kind) {
  switch (kind) {
    case FitInputError::Kind::short_window: return "short_window";
    case FitInputError::Kind::constant_force: return "constant_force";
    case FitInputError::Kind::non_finite: return "non_finite";
    case FitInputError::Kind::missing_column: return "missing_column";
    case FitInputError::Kind::not_a_run: return "not_a_run";
    case FitInputError::Kind::bad_option: return "bad_option";
    case FitInputError::Kind::bad_time: return "bad_time";
  }
  return "unknown";
}

double ClippedSine::operator()(double t) const {
  const double g = A * std::sin(kTwoPi * f * t + phi) + b;
  return clip_active ? std::min(c, g) : g;
}

ClippedSine SineFit::model(std::size_t trace) const {
  return {A.value, b.value, c.value, f_trace.at(trace).value, phi.at(trace).value, clip_active};
}

double estimate_frequency(const TraceView& trace) {
  check_trace(trace);
  return start_values(trace, 0.0).f;
}

SineFit fit_clipped_sine(std::span<const double> t, std::span<const double> F, const FitOptions& options) {
  const TraceView trace{t, F};
  return make_fit(std::span<const TraceView>(&trace, 1), fit_one(trace, options));
}

SineFit fit_clipped_sine_pooled(std::span<const TraceView> traces, const FitOptions& options) {
  if (traces.empty()) throw std::invalid_argument("fit_clipped_sine_pooled: no traces");
  std::vector<Solved> each;
  for (const TraceView& trace : traces) each.push_back(fit_one(trace, options));
  if (traces.size() == 1) return make_fit(traces, each[0]);
  // Start from the median of the separate fits' shapes, each trace from its own rate.
  Parameters p;
  for (int i = 0; i < 3; ++i) {
    std::vector<double> v;
    for (const Solved& s : each) v.push_back(s.p.shape[i]);
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    p.shape[i] = v[v.size() / 2];
  }
  const auto clipped = std::count_if(each.begin(), each.end(), [](const Solved& s) { return s.p.clip; });
  p.clip = 2 * clipped > static_cast<long>(each.size());
  for (const Solved& s : each) p.rate.push_back(s.p.rate[0]);
  return make_fit(traces, solve(traces, p, options, kFullIterations, true));
}

double exact_cost(const SineFit& fit, std::span<const TraceView> traces) {
  double cost = 0;
  for (std::size_t k = 0; k < traces.size(); ++k) {
    const ClippedSine m = fit.model(k);
    for (std::size_t i = 0; i < traces[k].t.size(); ++i) {
      const double e = m(traces[k].t[i]) - traces[k].F[i];
      cost += 0.5 * e * e;
    }
  }
  return cost;
}

WaveEstimate waves_from_phases(std::span<const double> phases, int segments) {
  WaveEstimate w;
  if (phases.empty()) return w;
  w.unwrapped.push_back(phases[0]);
  for (std::size_t i = 1; i < phases.size(); ++i) w.unwrapped.push_back(w.unwrapped.back() + wrap(phases[i] - phases[i - 1]));
  const double n = static_cast<double>(phases.size());
  if (phases.size() < 2) return w;
  double si = 0, sp = 0, sii = 0, sip = 0;
  for (std::size_t i = 0; i < phases.size(); ++i) {
    const double x = static_cast<double>(i + 1);
    si += x;
    sp += w.unwrapped[i];
    sii += x * x;
    sip += x * w.unwrapped[i];
  }
  const double slope = (n * sip - si * sp) / (n * sii - si * si);
  w.waves = slope * segments / kTwoPi;
  return w;
}

SineConfig fitted_sine_config(const SineFit& fit, double waves, const SineConfig& base) {
  SineConfig s = base;
  s.amplitude_N = fit.A.value;
  s.offset_N = fit.b.value;
  s.clip_N = fit.clip_active ? fit.c.value : fit.A.value + fit.b.value;
  s.frequency_Hz = fit.f.value;
  s.waves = waves;
  if (!(s.clip_N > 0) || waves == 0)
    throw FitFailure("the fitted sine cannot drive controller A: it needs a positive clip and a nonzero wave count");
  return s;
}

}  // namespace wormtune
