#include "wormtune/shc_controller.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace wormtune {

namespace {

// The paper's mean dwell of one SHC node (Fig. 7), fbar's prior until a node's first
// interval is measured. It is also the onset interval of this network at eps = 1e-12.
constexpr double prior_dwell_s = 0.176;

// G rises linearly from 0 N at the tail segment to G_max at the head (eq. 11): anchoring
// harder at the front reduces backward slip. n >= 3 (validated with the config).
std::vector<double> onset_decrements(double G_max, int n) {
  std::vector<double> G(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) G[static_cast<std::size_t>(k)] = G_max * k / (n - 1);
  return G;
}

}  // namespace

AnchorProgressLaw::AnchorProgressLaw(const ControllerConfig& config, int segments, double l0, double K)
    : anchor_(config.anchor),
      limits_(config.limits),
      progress_(config.progress),
      threshold_(config.shc.threshold),
      segment_{l0, K},
      n_(segments),
      G_(onset_decrements(config.anchor.G_max_N, segments)),
      F_(static_cast<std::size_t>(segments), 0.0),
      F_onset_(static_cast<std::size_t>(segments), 0.0),
      anchoring_(static_cast<std::size_t>(segments), 0) {}

void AnchorProgressLaw::update(std::span<const double> a, double fbar, const ControlInput& in) {
  // One rule per segment and tick: eq. 11 on the tick the node turns active, eq. 12 while
  // it stays active, eq. 13 on the tick it turns inactive, eq. 14 otherwise.
  for (int k = 0; k < n_; ++k) {
    const auto i = static_cast<std::size_t>(k);
    const bool active = a[i] > threshold_;
    const double F = F_[i];
    if (active && !anchoring_[i]) {
      F_[i] = limited(F, F - G_[i], Change::jump);
      F_onset_[i] = anchor_.onset_after_decrement ? F_[i] : F;
    } else if (active) {
      F_[i] = limited(F, F + anchor_rate(k, in) * in.dt, Change::integrated);
    } else if (anchoring_[i]) {
      F_[i] = limited(F, std::max(F, F_onset_[i]) + G_[i], Change::jump);
    } else {
      F_[i] = limited(F, F + progress_rate(k, a, in.length) * fbar * in.dt, Change::integrated);
    }
    anchoring_[i] = active;
  }
}

// Eq. 12, dF/dt while anchoring: slip presses harder; without slip the normal force is
// driven to its set point (more compression when N is short of it).
double AnchorProgressLaw::anchor_rate(int k, const ControlInput& in) const {
  const auto i = static_cast<std::size_t>(k);
  const double slip = std::abs(in.contact_shift_m[i]);  // eq. 10 over the last period
  const double no_slip = slip < anchor_.eps_slip_m ? 1.0 : 0.0;
  return -anchor_.P_s_N_per_m_s * slip + no_slip * anchor_.P_N_per_s * (in.mean_normal_N[i] - anchor_.N_set_N);
}

// Eq. 14 divided by fbar. Activity travels toward the tail (k+1 -> k -> k-1), so an active
// anterior neighbour means segment k anchors next: it retracts (shortens, widens). An active
// posterior neighbour has just taken the anchor over from k: it extends. Second neighbours
// likewise with c2, so the force rises by R over two dwells and falls by R over two more.
double AnchorProgressLaw::progress_rate(int k, std::span<const double> a, std::span<const double> l) const {
  auto at = [&](int j) { return a[static_cast<std::size_t>(wrap(j))]; };
  const double first = at(k - 1) - at(k + 1) * jacobian_ratio(k - 1, k + 1, l);
  const double second = at(k - 2) - at(k + 2) * jacobian_ratio(k - 2, k + 2, l);
  return progress_.R_N * (progress_.c1 * first + progress_.c2 * second);
}

// J(l_posterior)/J(l_anterior) of eq. 14, with J = dl/dF of a free segment (eq. 15): F
// enters the length balance as F l/h against the spring S(l), so J = (l/h) / S'(l). It
// scales the retraction so that it matches the paired extension in length; 1 unless asked.
double AnchorProgressLaw::jacobian_ratio(int posterior, int anterior, std::span<const double> l) const {
  if (!progress_.jacobian_ratio) return 1.0;
  auto J = [&](int j) {
    const double lj = l[static_cast<std::size_t>(wrap(j))];
    return lj / segment_.height(lj) / segment_.dspring(lj);
  };
  return J(posterior) / J(anterior);
}

// The per-tick change limits (on the onset/exit jumps only if anchor.limit_jumps), then
// the force bounds.
double AnchorProgressLaw::limited(double from, double to, Change change) const {
  if (change == Change::integrated || anchor_.limit_jumps) {
    to = std::clamp(to, from - limits_.max_drop_N, from + limits_.max_rise_N);
  }
  return std::clamp(to, limits_.min_N, limits_.max_N);
}

ProgressRate::ProgressRate(const ProgressConfig& config, int nodes, int waves)
    : per_cycle_(config.fbar == "cycle"),
      scale_(config.fbar_scale),
      n_(nodes),
      last_onset_(static_cast<std::size_t>(nodes), std::numeric_limits<double>::quiet_NaN()),
      interval_(static_cast<std::size_t>(nodes), per_cycle_ ? prior_dwell_s * nodes / waves : prior_dwell_s) {}

void ProgressRate::onset(int node, double t) {
  const auto i = static_cast<std::size_t>(node);
  const double own = last_onset_[i];
  const double reference = per_cycle_ ? own : last_onset_[static_cast<std::size_t>((node + 1) % n_)];
  // A dwell counts only if the activity came from the predecessor, i.e. its onset is
  // newer than this node's last one (NaN compares false: no onset yet).
  const bool handed_over = per_cycle_ || !(own >= reference);
  if (!std::isnan(reference) && handed_over) interval_[i] = t - reference;
  last_onset_[i] = t;
}

double ProgressRate::fbar() const {
  const double mean = std::accumulate(interval_.begin(), interval_.end(), 0.0) / n_;
  return scale_ / mean;
}

ShcController::ShcController(const Config& config, NoiseFeedback feedback)
    : feedback_(feedback),
      gains_(config.controller.feedback),
      eps_(config.controller.shc.eps),
      n_(config.body.segments),
      network_(n_, config.controller.shc.waves, config.controller.shc, config.seed),
      rate_(config.controller.progress, n_, config.controller.shc.waves),
      law_(config.controller, n_, config.body.link_length_m, config.body.spring_K_N),
      eta_(static_cast<std::size_t>(n_), eps_),
      trace_(static_cast<std::size_t>(3 * n_), 0.0) {}

void ShcController::tick(const ControlInput& in, std::span<double> force_N) {
  update_noise(in.mean_normal_N);
  network_.step(in.dt, eta_);  // at the fixed control period, whatever the body's step
  for (int k = 0; k < n_; ++k) {
    if (network_.active(k) && !law_.anchoring(k)) rate_.onset(k, in.t);
  }
  law_.update(network_.activation(), rate_.fbar(), in);
  std::ranges::copy(law_.force(), force_N.begin());
  record_trace();
}

// Eq. 16 with the normal force averaged over the last control period (it scales like
// 1/dt at impacts when sampled). B keeps eta = eps from construction.
void ShcController::update_noise(std::span<const double> mean_normal_N) {
  if (feedback_ == NoiseFeedback::none) return;
  for (int k = 0; k < n_; ++k) {
    const auto i = static_cast<std::size_t>(k);
    eta_[i] = eps_ + gains_.kappa * std::pow(mean_normal_N[i], gains_.p);
  }
}

std::vector<std::string> ShcController::trace_names() const {
  std::vector<std::string> names;
  for (const char* signal : {"a", "anchor", "eta"})
    for (int i = 1; i <= n_; ++i) names.push_back(signal + std::to_string(i));
  return names;
}

void ShcController::record_trace() {
  const auto n = static_cast<std::size_t>(n_);
  const auto a = network_.activation();
  for (std::size_t i = 0; i < n; ++i) {
    trace_[i] = a[i];
    trace_[n + i] = law_.anchoring(static_cast<int>(i)) ? 1.0 : 0.0;
    trace_[2 * n + i] = eta_[i];
  }
}

}  // namespace wormtune
