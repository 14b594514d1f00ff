#include "wormtune/shc.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>

namespace wormtune {

namespace {

// Coefficient c_d of eq. 8: how strongly node i+d (mod n) inhibits node i. Activity
// moves i -> i-1, so i+1 is i's predecessor and i-1 = i+(n-1) its successor. With
// wavelength L = n / waves, offset d lies in wave w = d / L at phase p = d mod L:
//   d = 0            1      self-limitation
//   p = 0, w >= 1    0      the node a whole wave away is active together with i
//   p = 1            0      the predecessors (in every wave) hand their activity to i
//   d = n - 1        gamma  i's own successor: it ends i's dwell
//   p = L - 1        zeta   the other waves' successors, just short of the next wave
//   otherwise        gamma  every other node
// For n = 12, 2 waves this is eq. 8's row [1, 0, g, g, g, z, 0, 0, g, g, g, g]; for one
// wave it is the plain SHC ring [1, 0, g, ..., g].
double coupling(int d, int n, int wavelength, double gamma, double zeta) {
  const int phase = d % wavelength;
  if (d == 0) return 1.0;
  if (phase == 0 || phase == 1) return 0.0;
  if (d == n - 1) return gamma;
  if (phase == wavelength - 1) return zeta;
  return gamma;
}

// The head-most node of each wave (n-1, n-1-L, ...) sits at its saddle a = 1, every
// other node at 0. The cycle itself passes there (up to noise), so the first dwell is
// already an ordinary one: the noise (eta > 0) lifts the successors off 0 as at every
// later saddle, and no transient from an arbitrary state has to die out.
std::vector<double> initial_state(int n, int waves) {
  std::vector<double> a(static_cast<std::size_t>(n), 0.0);
  const int wavelength = n / waves;
  for (int w = 0; w < waves; ++w) a[static_cast<std::size_t>(n - 1 - w * wavelength)] = 1.0;
  return a;
}

bool seen(double onset) { return !std::isnan(onset); }  // NaN: no onset yet

}  // namespace

Eigen::MatrixXd shc_connection_matrix(int n, int waves, double gamma, double zeta) {
  if (waves < 1 || n < 1 || n % waves != 0 || n / waves < 4) {
    throw std::invalid_argument(
        "shc_connection_matrix: n = " + std::to_string(n) + " nodes and " + std::to_string(waves) +
        " waves need a whole wavelength n / waves of at least 4 nodes (self, predecessor, "
        "successor and an inhibited node)");
  }
  const int wavelength = n / waves;
  Eigen::MatrixXd c(n, n);
  for (int i = 0; i < n; ++i) {
    for (int d = 0; d < n; ++d) c(i, (i + d) % n) = coupling(d, n, wavelength, gamma, zeta);
  }
  return c;
}

ShcNetwork::ShcNetwork(int n, int waves, const ShcConfig& config, std::uint64_t seed)
    : n_(n),
      waves_(waves),
      alpha_(config.alpha_per_s),
      threshold_(config.threshold),
      rho_(config.alpha_per_s * shc_connection_matrix(n, waves, config.gamma, config.zeta)),
      a_(initial_state(n, waves)),
      next_(a_.size()),
      rng_(seed, rng_stream::shc_noise) {}

void ShcNetwork::step(double dt, std::span<const double> eta) {
  const double sqrt_dt = std::sqrt(dt);
  for (int i = 0; i < n_; ++i) {
    // Explicit loop in a fixed order: the result does not depend on Eigen's kernels.
    double inhibition = 0.0;
    for (int j = 0; j < n_; ++j) inhibition += rho_(i, j) * a_[static_cast<std::size_t>(j)];
    const auto k = static_cast<std::size_t>(i);
    const double drift = a_[k] * (alpha_ - inhibition) * dt;
    const double noise = eta[k] * sqrt_dt * rng_.normal();
    next_[k] = std::clamp(a_[k] + drift + noise, 0.0, 1.0);
  }
  a_.swap(next_);
}

ShcTimer::ShcTimer(const ShcNetwork& net)
    : n_(net.size()),
      was_active_(static_cast<std::size_t>(n_)),
      onset_(static_cast<std::size_t>(n_), std::numeric_limits<double>::quiet_NaN()) {
  for (int i = 0; i < n_; ++i) was_active_[static_cast<std::size_t>(i)] = net.active(i);
}

void ShcTimer::observe(double t, const ShcNetwork& net, double from_s) {
  const bool record = t >= from_s;
  for (int i = 0; i < n_; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const bool now = net.active(i);
    if (now && !was_active_[k]) {
      const double predecessor = onset_[static_cast<std::size_t>((i + 1) % n_)];
      const bool handed_over = seen(predecessor) && !(onset_[k] >= predecessor);
      if (record && handed_over) interval_.push_back(t - predecessor);
      if (record && seen(onset_[k])) cycle_.push_back(t - onset_[k]);
      onset_[k] = t;
    } else if (!now && was_active_[k] && record && seen(onset_[k])) {
      above_.push_back(t - onset_[k]);
    }
    was_active_[k] = now;
  }
}

double ShcTimer::mean(const std::vector<double>& v) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  return std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
}

}  // namespace wormtune
