// The least-squares fit of controller A's waveform to a force trace (Ceres):
//
//   F(t) = min(c, A sin(2 pi f t + phi) + b),   A > 0, f > 0,
//
// the clipped sine of eq. 6 (Daltorio et al. 2013, section 5.1: the paper fitted it to
// controller C's 6th-segment force). Several traces (seeds, or segments) can be pooled:
// they share the waveform A, b, c, and each has its own frequency and phase (an SHC
// controller's seeds run at rates a few percent apart; one shared f would let their
// phases drift apart over the window and shrink the common amplitude).
//
// The min is treated EXACTLY: each sample's residual is that of its active branch,
// min(c, g) - F with g = A sin(.) + b, so the clip's Jacobian column is 1 on the clipped
// samples and 0 elsewhere and the other columns are g's on the unclipped ones. The cost
// is continuous and smooth away from the samples that sit exactly on the kink (a set of
// measure zero), so a point where the active branches' gradient vanishes is a true local
// minimum of the exact cost. A smooth minimum would minimise a different cost and need a
// continuation to reach this one, for nothing: Levenberg-Marquardt converges on the
// piecewise-smooth cost directly. tests/test_sine_fit.cc shows that no perturbation of
// the answer lowers the exact cost.
//
// When no sample is clipped, or the clip lowers the cost by less than the BIC's price of
// one parameter (N ln(RSS_sine / RSS_clipped) < ln N), the clip is reported inactive and
// the plain sine (c = infinity) is the answer.
#pragma once

#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "wormtune/config.h"

namespace wormtune {

// A bad force trace: a named error (the CLI gives it exit 2).
class FitInputError : public std::runtime_error {
 public:
  enum class Kind { short_window, constant_force, non_finite, missing_column, not_a_run, bad_option, bad_time };
  FitInputError(Kind kind, const std::string& message) : std::runtime_error(message), kind_(kind) {}
  Kind kind() const { return kind_; }

 private:
  Kind kind_;
};
const char* to_string(FitInputError::Kind kind);

// The solver could not fit (no usable solution, a singular covariance): exit 3.
class FitFailure : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The model's parameters; c is ignored (no clip) unless clip_active.
struct ClippedSine {
  double A = 0, b = 0, c = 0, f = 0, phi = 0;
  bool clip_active = true;
  double operator()(double t) const;
};

// One trace: sample times (s) and forces (N), of equal length.
struct TraceView {
  std::span<const double> t;
  std::span<const double> F;
};

struct FitOptions {
  std::string loss = "none";   // "none", "huber" or "cauchy"
  double loss_scale_N = 1.0;   // the robust loss's scale: residuals beyond it count less
  int phase_starts = 4;        // phi0 + 2 pi j / phase_starts, j = 0..: one step each, the best solved
  // > 0: the fit starts at this frequency (and keeps within an octave of it) instead of the
  // data's crossings, e.g. at segment 6's for the other segments of the same body, whose
  // irregular cycles can miscount.
  double frequency_start_Hz = 0;
};

struct Estimate {
  double value = 0;
  double se = 0;  // standard error: Ceres' covariance scaled by the residual variance
};

struct SineFit {
  Estimate A, b, c;              // c is A + b (the sine's top, no clip) when !clip_active
  Estimate f;                    // the traces' mean frequency
  std::vector<Estimate> f_trace; // one per trace
  std::vector<Estimate> phi;     // one per trace, at t = 0, wrapped to (-pi, pi]
  bool clip_active = true;
  long samples = 0;
  long clipped_samples = 0;      // samples on the clip's branch at the answer
  double rmse_N = 0;             // sqrt(mean squared residual)
  double r2 = 0;                 // 1 - RSS / total sum of squares about the mean
  double cost = 0;               // Ceres' cost (1/2 sum of (robustified) squared residuals)
  int iterations = 0;            // Levenberg-Marquardt iterations of the winning start
  ClippedSine model(std::size_t trace = 0) const;
  double b_over_A() const { return b.value / A.value; }
  double c_over_A() const { return c.value / A.value; }
};

// Fits one trace: starting values from the data (frequency from its upward crossings of
// the mid level, A and b from its quantiles, c from its top, the phase from the
// fundamental's projection), FitOptions::phase_starts Levenberg-Marquardt solves, the
// lowest cost kept, then the covariance. Single-threaded: the same data give the same
// bits. Throws FitInputError for NaN, a constant force or fewer than two periods;
// FitFailure when the solver fails.
SineFit fit_clipped_sine(std::span<const double> t, std::span<const double> F, const FitOptions& options);

// The starting frequency of a fit (Hz): upward crossings of the mid level (halfway between
// the 5% and 95% quantiles) over their span.
// Throws FitInputError like the fit.
double estimate_frequency(const TraceView& trace);

// Fits the traces together (shared A, b, c; a frequency and a phase each), starting from
// the median of their separate fits. One trace gives fit_clipped_sine's answer.
SineFit fit_clipped_sine_pooled(std::span<const TraceView> traces, const FitOptions& options);

// The exact model's cost 1/2 sum (min(c, A sin + b) - F)^2 over the traces, for checking.
double exact_cost(const SineFit& fit, std::span<const TraceView> traces);

// The wave along the body from the segments' phases (segment i = 1..n, phases[i - 1]):
// successive differences unwrapped to (-pi, pi], then the least-squares slope s of phase
// against i; waves = s n / (2 pi), as in eq. 6's 2 pi (f t + waves i / n). Positive: the
// phase grows toward the head, the wave runs toward the tail (the forward gait). The
// unwrapping takes the nearest branch, so a wave shorter than two segments aliases.
struct WaveEstimate {
  double waves = 0;
  std::vector<double> unwrapped;  // the phases, unwrapped along the body
};
WaveEstimate waves_from_phases(std::span<const double> phases, int segments);

// Controller A's config from a fit: its A, b, clip (A + b when the clip is inactive),
// f and `waves`; the ramp of `base`. Eq. 6 has no phase of its own: the phase only shifts
// time, and the run starts from rest anyway.
SineConfig fitted_sine_config(const SineFit& fit, double waves, const SineConfig& base);

}  // namespace wormtune
