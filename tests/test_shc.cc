#include "wormtune/shc.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <new>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "allocation_counter.h"  // replaces operator new: one file per test binary

namespace wormtune {
namespace {

constexpr double g = 3.0;
constexpr double z = 0.025;

TEST(ShcConnectionMatrix, PaperRowForTwelveNodesTwoWaves) {
  const Eigen::MatrixXd c = shc_connection_matrix(12, 2, g, z);
  const double row[12] = {1, 0, g, g, g, z, 0, 0, g, g, g, g};  // eq. 8
  for (int d = 0; d < 12; ++d) EXPECT_EQ(c(0, d), row[d]) << "d = " << d;
}

TEST(ShcConnectionMatrix, IsCirculant) {
  for (auto [n, waves] : {std::pair{12, 2}, std::pair{18, 3}, std::pair{12, 1}}) {
    const Eigen::MatrixXd c = shc_connection_matrix(n, waves, g, z);
    for (int i = 0; i < n; ++i) {
      for (int d = 0; d < n; ++d)
        ASSERT_EQ(c(i, (i + d) % n), c(0, d)) << n << " " << i << " " << d;
    }
  }
}

TEST(ShcConnectionMatrix, GeneralisesToThreeWavesAndOneWave) {
  const Eigen::MatrixXd c3 = shc_connection_matrix(18, 3, g, z);
  const double row3[18] = {1, 0, g, g, g, z, 0, 0, g, g, g, z, 0, 0, g, g, g, g};
  for (int d = 0; d < 18; ++d) EXPECT_EQ(c3(0, d), row3[d]) << "d = " << d;

  const Eigen::MatrixXd c1 = shc_connection_matrix(12, 1, g, z);  // the plain SHC ring
  EXPECT_EQ(c1(0, 0), 1.0);
  EXPECT_EQ(c1(0, 1), 0.0);
  for (int d = 2; d < 12; ++d) EXPECT_EQ(c1(0, d), g) << "d = " << d;
}

TEST(ShcConnectionMatrix, RejectsShortOrFractionalWaves) {
  EXPECT_THROW(shc_connection_matrix(12, 5, g, z), std::invalid_argument);  // L = 2.4
  EXPECT_THROW(shc_connection_matrix(12, 4, g, z), std::invalid_argument);  // L = 3
  EXPECT_THROW(shc_connection_matrix(12, 0, g, z), std::invalid_argument);
  EXPECT_NO_THROW(shc_connection_matrix(8, 2, g, z));  // L = 4
}

TEST(ShcNetwork, StartsAtTheHeadMostNodeOfEachWave) {
  const ShcNetwork net(12, 2, ShcConfig{}, 1);
  for (int i = 0; i < 12; ++i) EXPECT_EQ(net.active(i), i == 11 || i == 5) << i;
}

TEST(ShcNetwork, StepDoesNotAllocate) {
  ShcNetwork net(12, 2, ShcConfig{}, 1);
  const std::vector<double> eta(12, 1e-12);
  const long before = g_allocations;
  for (int s = 0; s < 1000; ++s) net.step(1e-3, eta);
  EXPECT_EQ(g_allocations, before);
}

TEST(ShcNetwork, SameSeedGivesIdenticalActivations) {
  ShcNetwork a(12, 2, ShcConfig{}, 42);
  ShcNetwork b(12, 2, ShcConfig{}, 42);
  ShcNetwork other(12, 2, ShcConfig{}, 43);
  const std::vector<double> eta(12, 1e-12);
  bool differs = false;
  for (int s = 0; s < 20000; ++s) {
    a.step(1e-3, eta);
    b.step(1e-3, eta);
    other.step(1e-3, eta);
    for (int i = 0; i < 12; ++i) {
      ASSERT_EQ(a.activation()[i], b.activation()[i]) << "step " << s << " node " << i;
      differs = differs || a.activation()[i] != other.activation()[i];
    }
  }
  EXPECT_TRUE(differs);
}

// ---- Timing (docs/model.md section 4, Fig. 7) ------------------------------------------------

struct Timing {
  double above, interval, cycle;
  std::size_t count;
};

Timing run_timing(double dt, std::uint64_t seed, double duration) {
  const ShcConfig config;
  ShcNetwork net(12, 2, config, seed);
  ShcTimer timer(net);
  const std::vector<double> eta(12, config.eps);
  const long steps = std::lround(duration / dt);
  for (long s = 1; s <= steps; ++s) {
    net.step(dt, eta);
    timer.observe(static_cast<double>(s) * dt, net, 2.0);
  }
  return {timer.mean_above_s(), timer.mean_interval_s(), timer.mean_cycle_s(),
          timer.intervals_s().size()};
}

// Measured (seed 1, 100 s after 2 s): dt = 1 ms: above 0.1531 s, onset interval 0.1776 s,
// cycle 1.0650 s; dt = 0.25 ms: 0.1420, 0.1663, 0.9979 s. (dt = 25 us: 0.138, 0.162, 0.972 s.)
TEST(ShcTiming, MatchesPaperAtOneMillisecond) {
  const Timing t = run_timing(1e-3, 1, 102.0);
  std::printf("dt = 1 ms: above 0.9 %.4f s, onset interval %.4f s, cycle %.4f s (%zu intervals)\n",
              t.above, t.interval, t.cycle, t.count);
  // The paper's 0.176 s per node is the onset interval (cycle / 6): measured +0.9%.
  EXPECT_NEAR(t.interval / 0.176, 1.0, 0.03);
  EXPECT_NEAR(t.cycle / (6.0 * t.interval), 1.0, 0.005);
  EXPECT_NEAR(t.cycle / 1.05, 1.0, 0.03);  // measured +1.4%
  // The time above 0.9 is shorter by the gap between one node's offset and the next
  // one's onset: measured 13.8% below the interval (13.0% below the paper's 0.176 s).
  EXPECT_GT(t.above / t.interval, 0.83);
  EXPECT_LT(t.above / t.interval, 0.89);
}

// Euler-Maruyama grows a node by (1 + alpha dt) per step, i.e. at ln(1 + alpha dt)/dt:
// 182 1/s instead of 200 at 1 ms, 195 at 0.25 ms, so the logarithmic escape is slower at
// the larger step. Measured ratios 1 ms / 0.25 ms: interval 1.068, above 1.078, cycle 1.067.
TEST(ShcTiming, DependsOnTheStepBySeveralPercent) {
  const Timing coarse = run_timing(1e-3, 1, 102.0);
  const Timing fine = run_timing(2.5e-4, 1, 102.0);
  std::printf("dt = 0.25 ms: above 0.9 %.4f s, onset interval %.4f s, cycle %.4f s\n", fine.above,
              fine.interval, fine.cycle);
  std::printf("ratio 1 ms / 0.25 ms: above %.4f, interval %.4f, cycle %.4f\n",
              coarse.above / fine.above, coarse.interval / fine.interval,
              coarse.cycle / fine.cycle);
  EXPECT_NEAR(coarse.interval / fine.interval, 1.07, 0.02);
  EXPECT_NEAR(coarse.above / fine.above, 1.08, 0.02);
}

// ---- Travel direction and the two waves -------------------------------------------------

TEST(ShcNetwork, ActivityTravelsTailwardWithTwoWavesHalfABodyApart) {
  const ShcConfig config;
  ShcNetwork net(12, 2, config, 7);
  const std::vector<double> eta(12, config.eps);
  std::vector<double> onset(12, -1.0);
  std::vector<char> was(12);
  for (int i = 0; i < 12; ++i) was[static_cast<std::size_t>(i)] = net.active(i);
  long pairs = 0, pairs_half_body = 0, onsets = 0, handed_from_anterior = 0;
  for (long s = 1; s <= 60000; ++s) {
    const double t = static_cast<double>(s) * 1e-3;
    net.step(1e-3, eta);
    std::vector<int> act;
    for (int i = 0; i < 12; ++i) {
      const auto k = static_cast<std::size_t>(i);
      if (net.active(i)) act.push_back(i);
      if (net.active(i) && !was[k] && t > 2.0) {
        ++onsets;
        // The last neighbour to turn on before i is i+1 (anterior), never i-1.
        handed_from_anterior += onset[static_cast<std::size_t>((i + 1) % 12)] >
                                onset[static_cast<std::size_t>((i + 11) % 12)];
      }
      if (net.active(i) && !was[k]) onset[k] = t;
      was[k] = net.active(i);
    }
    if (t <= 2.0) continue;
    ASSERT_LE(act.size(), 2u) << "t = " << t;
    if (act.size() == 2) {
      const int d = act[1] - act[0];
      ASSERT_NE(d, 1) << "adjacent nodes active together at t = " << t;
      ASSERT_NE(d, 11) << "adjacent nodes active together at t = " << t;
      ++pairs;
      pairs_half_body += d == 6;
    }
  }
  std::printf(
      "onsets %ld, handed over from the anterior node %ld; two active %ld steps, "
      "half a body apart %ld\n",
      onsets, handed_from_anterior, pairs, pairs_half_body);
  EXPECT_GT(onsets, 600);
  EXPECT_EQ(handed_from_anterior, onsets);
  // When one wave has moved on and the other not yet, the two active nodes are 5 apart
  // for a few ms: measured 99.9% of the two-active steps are exactly 6 apart.
  EXPECT_GT(static_cast<double>(pairs_half_body) / static_cast<double>(pairs), 0.99);
}

// ---- A noise burst ends a dwell early ---------------------------------------------------

struct Onset {
  double t;
  int node;
};

// Runs 6 s at dt = 1 ms; optionally eta = 1 on `burst_node` for `burst_s` from `burst_t`.
std::vector<Onset> run_onsets(std::uint64_t seed, int burst_node, double burst_t, double burst_s) {
  const ShcConfig config;
  ShcNetwork net(12, 2, config, seed);
  std::vector<double> eta(12, config.eps);
  std::vector<char> was(12);
  for (int i = 0; i < 12; ++i) was[static_cast<std::size_t>(i)] = net.active(i);
  std::vector<Onset> onsets;
  for (long s = 1; s <= 6000; ++s) {
    const double t = static_cast<double>(s) * 1e-3;
    std::fill(eta.begin(), eta.end(), config.eps);
    if (burst_node >= 0 && t > burst_t && t <= burst_t + burst_s + 1e-9) {
      eta[static_cast<std::size_t>(burst_node)] = 1.0;
    }
    net.step(1e-3, eta);
    for (int i = 0; i < 12; ++i) {
      const auto k = static_cast<std::size_t>(i);
      if (net.active(i) && !was[k]) onsets.push_back({t, i});
      was[k] = net.active(i);
    }
  }
  return onsets;
}

double first_onset(const std::vector<Onset>& onsets, int node, double after) {
  for (const Onset& o : onsets) {
    if (o.node == node && o.t > after) return o.t;
  }
  return NAN;
}

// A 5 ms burst on the successor of the active node, 40 ms into its dwell. The burst
// usually lifts the successor far above the noise floor and it turns on within tens of
// ms; but the kicks are random and a is clamped at 0, so when the last kicks push it
// below 0 the burst leaves it at exactly 0 and its escape starts over (measured: 39 of
// 50 seeds shortened, 16 of these 20). The network mostly stays phase-locked: the
// advanced wave waits for the other one at its next saddle, so 1.5 s later the onsets
// are where they are without the burst (same seed, same noise draws). Measured over the
// 16: largest shift of any node's onset under 0.5 ms in 10 cases, 1 ms in 2, and 11, 20,
// 34 and 90 ms (the whole network advanced) in the others: median 0.
TEST(ShcNetwork, NoiseBurstEndsTheDwellEarlyWithoutShiftingThePhase) {
  const double mean_interval = 0.178;  // dt = 1 ms, see ShcTiming
  std::vector<double> shifts;
  const int seeds = 20;
  for (std::uint64_t seed = 1; seed <= seeds; ++seed) {
    const std::vector<Onset> calm = run_onsets(seed, -1, 0.0, 0.0);
    const auto target =
        *std::find_if(calm.begin(), calm.end(), [](const Onset& o) { return o.t > 3.0; });
    const int successor = (target.node + 11) % 12;
    const std::vector<Onset> burst = run_onsets(seed, successor, target.t + 0.04, 0.005);
    const double interval = first_onset(burst, successor, target.t) - target.t;
    if (interval >= 0.5 * mean_interval) continue;
    double shift = 0;
    for (int i = 0; i < 12; ++i) {
      shift = std::max(shift, std::fabs(first_onset(burst, i, 4.5) - first_onset(calm, i, 4.5)));
    }
    shifts.push_back(shift);
  }
  std::sort(shifts.begin(), shifts.end());
  std::printf("burst shortened the dwell in %zu of %d seeds; largest onset shift 1.5 s later:",
              shifts.size(), seeds);
  for (double s : shifts) std::printf(" %.3f", s);
  std::printf(" s\n");
  ASSERT_GE(shifts.size(), 15u);
  EXPECT_LT(shifts[shifts.size() / 2], 0.005);
}

}  // namespace
}  // namespace wormtune
