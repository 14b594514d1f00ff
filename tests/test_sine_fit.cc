// The clipped-sine fit (optim/fit/sine_fit.h) on synthetic traces of known parameters, and on
// a run of controller A itself.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <numbers>
#include <vector>

#include "optim/fit/force_trace.h"
#include "optim/fit/sine_fit.h"
#include "wormtune/rng.h"
#include "wormtune/simulate.h"

namespace wormtune {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

struct Synthetic {
  std::vector<double> t, F;
  TraceView view() const { return {t, F}; }
};

// The truth sampled every dt on [t0, t1], plus Gaussian noise of sd sigma.
Synthetic sample(const ClippedSine& truth, double t0, double t1, double dt, double sigma, Rng* rng) {
  Synthetic s;
  for (long k = 0; t0 + k * dt <= t1; ++k) {
    s.t.push_back(t0 + k * dt);
    s.F.push_back(truth(s.t.back()) + (sigma > 0 ? sigma * rng->normal() : 0.0));
  }
  return s;
}

const ClippedSine kPaper{70.0, 7.5, 50.0, 0.95, 0.3, true};

TEST(SineFit, RecoversANoiseFreeClippedSine) {
  const Synthetic s = sample(kPaper, 2.5, 12.5, 1e-3, 0, nullptr);
  const SineFit fit = fit_clipped_sine(s.t, s.F, {});
  EXPECT_TRUE(fit.clip_active);
  EXPECT_NEAR(fit.A.value, 70.0, 1e-8);
  EXPECT_NEAR(fit.b.value, 7.5, 1e-8);
  EXPECT_NEAR(fit.c.value, 50.0, 1e-8);
  EXPECT_NEAR(fit.f.value, 0.95, 1e-10);
  EXPECT_NEAR(fit.phi[0].value, 0.3, 1e-8);
  EXPECT_GT(fit.r2, 1 - 1e-12);
  EXPECT_NEAR(fit.b_over_A(), 7.5 / 70, 1e-9);
}

TEST(SineFit, AClipAboveTheCrestIsInactive) {
  ClippedSine truth = kPaper;
  truth.c = 200.0;
  const Synthetic s = sample(truth, 0, 8, 2e-3, 0, nullptr);
  const SineFit fit = fit_clipped_sine(s.t, s.F, {});
  EXPECT_FALSE(fit.clip_active);
  EXPECT_EQ(fit.clipped_samples, 0);
  EXPECT_NEAR(fit.A.value, 70.0, 1e-8);
  EXPECT_NEAR(fit.c.value, 77.5, 1e-8);  // reported as the crest
  EXPECT_NEAR(fit.f.value, 0.95, 1e-10);
}

// With noise sigma, the estimates fall within a few standard errors, and those are the
// ones of the theory: for a plain sine, se(b) = sigma / sqrt(N), se(A) = sigma sqrt(2 / N).
TEST(SineFit, NoisyTracesAreRecoveredWithinTheirStandardErrors) {
  Rng rng(7, 100);
  const double sigma = 3.0;
  for (double clip : {50.0, 500.0}) {
    ClippedSine truth = kPaper;
    truth.c = clip;
    const Synthetic s = sample(truth, 3, 13, 1e-3, sigma, &rng);
    const SineFit fit = fit_clipped_sine(s.t, s.F, {});
    ASSERT_EQ(fit.clip_active, clip < 100) << clip;
    EXPECT_NEAR(fit.A.value, truth.A, 5 * fit.A.se);
    EXPECT_NEAR(fit.b.value, truth.b, 5 * fit.b.se);
    EXPECT_NEAR(fit.f.value, truth.f, 5 * fit.f.se);
    EXPECT_NEAR(fit.phi[0].value, truth.phi, 5 * fit.phi[0].se);
    EXPECT_NEAR(fit.rmse_N, sigma, 0.05 * sigma);
    if (fit.clip_active) {
      EXPECT_NEAR(fit.c.value, truth.c, 5 * fit.c.se);
    } else {
      const double n = static_cast<double>(s.t.size());
      EXPECT_NEAR(fit.b.se, sigma / std::sqrt(n), 0.05 * sigma / std::sqrt(n));
      EXPECT_NEAR(fit.A.se, sigma * std::sqrt(2 / n), 0.05 * sigma * std::sqrt(2 / n));
    }
  }
}

// Over many noise draws the 95% intervals (1.96 se) cover the truth 95% of the time: with
// 300 draws the count's sd is sqrt(300 .95 .05) = 3.8, and 3.5 sd is the tolerance.
TEST(SineFit, NinetyFivePercentIntervalsCoverTheTruth) {
  Rng rng(11, 101);
  const int draws = 300;
  int covered[5] = {};
  for (int d = 0; d < draws; ++d) {
    const Synthetic s = sample(kPaper, 2, 8, 5e-3, 4.0, &rng);
    const SineFit fit = fit_clipped_sine(s.t, s.F, {.loss = "none", .loss_scale_N = 1, .phase_starts = 1});
    ASSERT_TRUE(fit.clip_active);
    const Estimate e[5] = {fit.A, fit.b, fit.c, fit.f, fit.phi[0]};
    const double truth[5] = {kPaper.A, kPaper.b, kPaper.c, kPaper.f, kPaper.phi};
    for (int i = 0; i < 5; ++i) covered[i] += std::abs(e[i].value - truth[i]) <= 1.96 * e[i].se;
  }
  const double tolerance = 3.5 * std::sqrt(draws * 0.95 * 0.05);
  for (int i = 0; i < 5; ++i) EXPECT_NEAR(covered[i], 0.95 * draws, tolerance) << "parameter " << i;
}

// The answer is the EXACT model's optimum: no perturbation of it, along each parameter or
// in random directions, of a hundredth of a standard error to a few of them, lowers the
// exact cost (beyond its round-off).
TEST(SineFit, NoPerturbationLowersTheExactCost) {
  Rng rng(3, 102);
  const Synthetic s = sample(kPaper, 2.5, 12.5, 1e-3, 2.0, &rng);
  const SineFit fit = fit_clipped_sine(s.t, s.F, {});
  const TraceView trace = s.view();
  const double best = exact_cost(fit, {&trace, 1});
  auto lowered = [&](const double step[5]) {
    SineFit p = fit;
    Estimate* e[5] = {&p.A, &p.b, &p.c, &p.f, &p.phi[0]};
    for (int i = 0; i < 5; ++i) e[i]->value += step[i] * e[i]->se;
    return exact_cost(p, {&trace, 1}) < best * (1 - 1e-12);
  };
  for (double h : {0.01, 0.1, 1.0, 3.0}) {
    for (int i = 0; i < 5; ++i) {
      for (double sign : {-1.0, 1.0}) {
        double step[5] = {};
        step[i] = sign * h;
        EXPECT_FALSE(lowered(step)) << "parameter " << i << ", " << sign * h << " se";
      }
    }
    for (int r = 0; r < 40; ++r) {
      double step[5];
      for (double& x : step) x = h * rng.normal();
      EXPECT_FALSE(lowered(step)) << "random direction " << r << " at " << h << " se";
    }
  }
}

TEST(SineFit, IsDeterministic) {
  Rng rng(5, 103);
  const Synthetic s = sample(kPaper, 2.5, 12.5, 1e-3, 2.0, &rng);
  const SineFit a = fit_clipped_sine(s.t, s.F, {});
  const SineFit b = fit_clipped_sine(s.t, s.F, {});
  const double va[] = {a.A.value, a.b.value, a.c.value, a.f.value, a.phi[0].value, a.A.se, a.c.se, a.phi[0].se, a.cost};
  const double vb[] = {b.A.value, b.b.value, b.c.value, b.f.value, b.phi[0].value, b.A.se, b.c.se, b.phi[0].se, b.cost};
  EXPECT_EQ(std::memcmp(va, vb, sizeof va), 0);
}

TEST(SineFit, ARobustLossIgnoresOutliers) {
  Rng rng(9, 104);
  Synthetic s = sample(kPaper, 2.5, 8.5, 2e-3, 1.0, &rng);
  for (std::size_t i = 0; i < s.F.size(); i += 50) s.F[i] -= 60;  // 2% of samples far off
  const SineFit plain = fit_clipped_sine(s.t, s.F, {});
  const SineFit huber = fit_clipped_sine(s.t, s.F, {.loss = "huber", .loss_scale_N = 2.0, .phase_starts = 4});
  EXPECT_GT(std::abs(plain.b.value - kPaper.b), 0.5);
  EXPECT_NEAR(huber.b.value, kPaper.b, 0.2);
  EXPECT_NEAR(huber.A.value, kPaper.A, 0.3);
  EXPECT_NEAR(huber.c.value, kPaper.c, 0.3);
}

// Pooled traces share the waveform and keep their own rates: one at 0.9 Hz beside one at
// 0.95 Hz does not shrink the common amplitude.
TEST(SineFit, PoolsTracesWithTheirOwnFrequenciesAndPhases) {
  Rng rng(13, 105);
  ClippedSine other = kPaper;
  other.phi = -2.0;
  other.f = 0.9;
  const Synthetic s1 = sample(kPaper, 2, 10, 2e-3, 2.0, &rng), s2 = sample(other, 2, 10, 2e-3, 2.0, &rng);
  const TraceView traces[] = {s1.view(), s2.view()};
  const SineFit fit = fit_clipped_sine_pooled(traces, {});
  ASSERT_EQ(fit.phi.size(), 2u);
  EXPECT_NEAR(fit.phi[0].value, 0.3, 5 * fit.phi[0].se);
  EXPECT_NEAR(fit.phi[1].value, -2.0, 5 * fit.phi[1].se);
  EXPECT_NEAR(fit.f_trace[0].value, 0.95, 5 * fit.f_trace[0].se);
  EXPECT_NEAR(fit.f_trace[1].value, 0.9, 5 * fit.f_trace[1].se);
  EXPECT_NEAR(fit.f.value, 0.925, 5 * fit.f.se);
  EXPECT_NEAR(fit.A.value, 70, 5 * fit.A.se);
  EXPECT_NEAR(fit.c.value, 50, 5 * fit.c.se);
  const SineFit one = fit_clipped_sine(s1.t, s1.F, {});
  EXPECT_LT(fit.A.se, one.A.se);  // twice the data
}

TEST(SineFit, BadTracesGetTheirNamedErrors) {
  Synthetic s = sample(kPaper, 2, 12, 1e-2, 0, nullptr);
  auto kind_of = [](const Synthetic& x, FitOptions o = {}) {
    try {
      fit_clipped_sine(x.t, x.F, o);
    } catch (const FitInputError& e) {
      return e.kind();
    }
    ADD_FAILURE() << "no error";
    return FitInputError::Kind::bad_option;
  };
  Synthetic nan = s;
  nan.F[17] = std::nan("");
  EXPECT_EQ(kind_of(nan), FitInputError::Kind::non_finite);
  Synthetic flat = s;
  std::fill(flat.F.begin(), flat.F.end(), 12.0);
  EXPECT_EQ(kind_of(flat), FitInputError::Kind::constant_force);
  const Synthetic short_window = sample(kPaper, 2, 2 + 1.8 / 0.95, 1e-2, 0, nullptr);
  EXPECT_EQ(kind_of(short_window), FitInputError::Kind::short_window);
  EXPECT_EQ(kind_of(s, {.loss = "tukey", .loss_scale_N = 1, .phase_starts = 4}), FitInputError::Kind::bad_option);
}

TEST(SineFit, WavesFromPhases) {
  for (double w : {2.0, -2.0, 1.5}) {
    std::vector<double> phases;
    for (int i = 1; i <= 12; ++i) phases.push_back(std::remainder(0.7 + kTwoPi * w * i / 12, kTwoPi));
    EXPECT_NEAR(waves_from_phases(phases, 12).waves, w, 1e-12);
  }
}

// Controller A's own run, fitted after its ramp, gives back its parameters to 1e-6
// relative, segment by segment with eq. 6's phases 2 pi w i / n, and its wave count.
TEST(SineFit, ARunOfTheSineControllerFitsBackToItsParameters) {
  Config config;
  config.sim.duration_s = 9.0;
  const wormtune::Run run = simulate(config);
  ASSERT_EQ(run.status, RunStatus::ok) << run.reason;
  const ForceTrace trace = force_trace(run, config);
  const SineConfig& sine = config.controller.sine;
  std::vector<double> phases;
  for (int i = 1; i <= config.body.segments; ++i) {
    const TraceView w = trace.window(i, sine.ramp_s + 1e-9, trace.t.back());
    const SineFit fit = fit_clipped_sine(w.t, w.F, {});
    EXPECT_NEAR(fit.A.value, sine.amplitude_N, 1e-6 * sine.amplitude_N) << i;
    EXPECT_NEAR(fit.b.value, sine.offset_N, 1e-6 * sine.offset_N) << i;
    EXPECT_NEAR(fit.c.value, sine.clip_N, 1e-6 * sine.clip_N) << i;
    EXPECT_NEAR(fit.f.value, sine.frequency_Hz, 1e-6 * sine.frequency_Hz) << i;
    EXPECT_NEAR(std::remainder(fit.phi[0].value - kTwoPi * sine.waves * i / config.body.segments, kTwoPi), 0, 1e-6)
        << i;
    phases.push_back(fit.phi[0].value);
  }
  EXPECT_NEAR(waves_from_phases(phases, config.body.segments).waves, sine.waves, 1e-6);
}

}  // namespace
}  // namespace wormtune
