#include "wormtune/gait_follower.h"

#include <algorithm>
#include <cmath>

namespace wormtune {

namespace {

// Whether phase p lies in the cyclic interval [a, b) of [0, 1).
bool within(double p, double a, double b) { return a <= b ? (p >= a && p < b) : (p >= a || p < b); }

}  // namespace

GaitFollower::GaitFollower(const Config& config)
    : c_(config.controller.gait_follower),
      limits_(config.controller.limits),
      law_{config.body.link_length_m, config.body.spring_K_N},
      n_(config.body.segments),
      rows_(static_cast<double>(c_.gait.length_m.size())) {
  const auto& g = c_.gait;
  const auto n = static_cast<std::size_t>(n_), rows = g.length_m.size();
  landing_.assign(n, 0);
  liftoff_.assign(n, 0);
  peak_.assign(n, 0);
  lmax_.assign(n, 0);
  lc_.assign(n, 0);
  for (std::size_t k = 0; k < n; ++k) {
    double on_wall = 0, sum = 0;
    for (std::size_t r = 0; r < rows; ++r) {
      const std::size_t before = (r + rows - 1) % rows;
      if (g.contact[r][k] && !g.contact[before][k]) landing_[k] = r / rows_;
      if (!g.contact[r][k] && g.contact[before][k]) liftoff_[k] = r / rows_;
      if (g.length_m[r][k] > lmax_[k]) {
        lmax_[k] = g.length_m[r][k];
        peak_[k] = r / rows_;
      }
      if (g.contact[r][k]) {
        sum += g.length_m[r][k];
        ++on_wall;
      }
    }
    lc_[k] = sum / on_wall;  // the gait reader ensures one contact interval per segment
  }
  mode_.assign(n, Mode::free);
  for (std::size_t k = 0; k < n; ++k) {
    if (g.contact[0][k]) mode_[k] = Mode::anchored;
  }
  gave_up_.assign(n, 0);
  sensed_lc_ = lc_;
  search_m_.assign(n, 0);
  touch_x_.assign(n, 0);
  touch_t_.assign(n, -1e300);
  previous_x_.assign(n, 0);
  previous_t_.assign(n, -1e300);
  previous_lc_ = lc_;
  expected_m_.assign(n, 0);
  waited_s_.assign(n, 0);
  correction_N_.assign(n, 0);
  ref_.assign(n, 0);
  ref_rate_.assign(n, 0);
  floor_.assign(n, 0);
  trace_.assign(2 * n + 1, 0);
}

bool GaitFollower::rising(int k, double p) const {
  const auto i = static_cast<std::size_t>(k);
  return within(p, liftoff_[i], peak_[i]);
}

bool GaitFollower::approaching(int k, double p) const {
  const auto i = static_cast<std::size_t>(k);
  return within(p, peak_[i], landing_[i]);
}

double GaitFollower::column(const std::vector<std::vector<double>>& table, int k, double p) const {
  const double s = p * rows_;
  const auto r = static_cast<std::size_t>(std::floor(s)) % table.size(), next = (r + 1) % table.size();
  const double u = s - std::floor(s);
  const auto i = static_cast<std::size_t>(k);
  return (1.0 - u) * table[r][i] + u * table[next][i];
}

double GaitFollower::slope(int k, double p) const {
  const auto& L = c_.gait.length_m;
  const auto r = static_cast<std::size_t>(std::floor(p * rows_)) % L.size(), next = (r + 1) % L.size();
  const auto i = static_cast<std::size_t>(k);
  return (L[next][i] - L[r][i]) * rows_;
}

double GaitFollower::static_force(double l) const {
  const double arg = 0.5 * 3.14159265358979323846 * (l - law_.l0) / law_.l0;
  return law_.K * std::tan(arg) * law_.height(l) / l;
}

double GaitFollower::radius(double lc) const { return std::sqrt(law_.l0 * law_.l0 - 0.25 * lc * lc); }

// Segment k touched the wall: its contact length, and where (for the wall's slope); the
// touch-down before is kept for the head, which has no anterior neighbour to compare with.
void GaitFollower::touch_down(int k, const ControlInput& in) {
  const auto i = static_cast<std::size_t>(k);
  previous_x_[i] = touch_x_[i];
  previous_t_[i] = touch_t_[i];
  previous_lc_[i] = sensed_lc_[i];
  sensed_lc_[i] = in.length[i];
  touch_x_[i] = 0.5 * (in.x[i] + in.x[i + 1]);
  touch_t_[i] = in.t;
}

// The wall's slope dr/dx between two touch-downs (where, and the contact length); 0 if they
// are too close together to tell.
double GaitFollower::slope_between(double x0, double lc0, double x1, double lc1) const {
  const double dx = x1 - x0;
  if (!(std::abs(dx) > 1e-3 * law_.l0)) return 0.0;
  return (radius(lc1) - radius(lc0)) / dx;
}

// The wall's slope where segment k touched, from its touch-down and its anterior neighbour's
// (within a period); the head has none and compares with its own touch-down of the cycle
// before (within 1.5 periods: the clock may have waited), a stride behind. 0 if unknown.
double GaitFollower::wall_slope(int k) const {
  const auto i = static_cast<std::size_t>(k);
  if (k + 1 >= n_) {
    if (!(previous_t_[i] > touch_t_[i] - 1.5 * c_.gait.period_s)) return 0.0;
    return slope_between(touch_x_[i], sensed_lc_[i], previous_x_[i], previous_lc_[i]);
  }
  if (!(touch_t_[i + 1] > touch_t_[i] - c_.gait.period_s)) return 0.0;
  return slope_between(touch_x_[i], sensed_lc_[i], touch_x_[i + 1], sensed_lc_[i + 1]);
}

// Touch-downs, lift-offs and searches at the current phase, from what the segments sense.
void GaitFollower::sense(const ControlInput& in) {
  for (int k = 0; k < n_; ++k) {
    const auto i = static_cast<std::size_t>(k);
    const bool touching = in.mean_normal_N[i] > c_.touch_normal_N || on_wall(in.state[i]);
    const bool rises = rising(k, phase_), due = !rises && !approaching(k, phase_);
    switch (mode_[i]) {
      case Mode::anchored:
        if (rises) mode_[i] = Mode::free;  // lift-off
        break;
      case Mode::searching:
        if (in.length[i] <= expected_m_[i]) waited_s_[i] += in.dt;
        search_m_[i] = std::max(c_.search_floor_m, search_m_[i] - c_.search_speed_mps * in.dt);
        if (touching) {
          mode_[i] = Mode::anchored;
          touch_down(k, in);
          correction_N_[i] = 0;
        } else if (waited_s_[i] >= c_.max_wait_s || rises) {
          mode_[i] = Mode::free;  // no wall within reach: go on without this anchor
          gave_up_[i] = 1;
          sensed_lc_[i] = search_m_[i];
        }
        break;
      case Mode::free:
        if (rises) {
          gave_up_[i] = 0;
          // A wall met on the way up is a contact length too: keep the profile off it.
          if (touching && in.mean_normal_N[i] > c_.touch_normal_N) sensed_lc_[i] = std::max(sensed_lc_[i], in.length[i]);
        } else if (touching && !gave_up_[i]) {
          mode_[i] = Mode::anchored;  // early (approaching) or on time
          touch_down(k, in);
          correction_N_[i] = 0;  // the gait's force is continuous at its landing
        } else if (due && !gave_up_[i]) {
          mode_[i] = Mode::searching;  // late: the wall is further out than predicted
          search_m_[i] = ref_[i];  // the predicted contact length
          expected_m_[i] = ref_[i];
          waited_s_[i] = 0;
        }
        break;
    }
  }
}

// Where segment k will land, from what its anterior neighbours found just ahead: the wall
// through their two touch-downs (within a period of each other), extrapolated to where k
// is now, but no longer than the neighbour's contact length (a longer guess makes the wave
// wait); without a slope, the neighbour's contact length. Extrapolating by where the
// touch-downs were, not by the neighbours' count, took the development pipes' slip from
// 1.20 to 1.11 J/m, or with the head's slope from 1.11 to 1.07 (docs/follower.md).
double GaitFollower::predicted_contact(int k, std::span<const double> x) const {
  const auto i = static_cast<std::size_t>(k);
  if (k + 1 >= n_) return sensed_lc_[i];
  const double next = sensed_lc_[i + 1];
  const double slope = k + 2 < n_ && touch_t_[i + 2] > touch_t_[i + 1] - c_.gait.period_s
                           ? slope_between(touch_x_[i + 2], sensed_lc_[i + 2], touch_x_[i + 1], next)
                           : 0.0;
  if (slope == 0.0) return std::max(c_.search_floor_m, next);
  const double r = radius(next) + (0.5 * (x[i] + x[i + 1]) - touch_x_[i + 1]) * slope;
  const double lc = 2 * std::sqrt(std::max(0.0, law_.l0 * law_.l0 - r * r));
  return std::clamp(std::min(lc, next), c_.search_floor_m, lmax_[i]);
}

// The reference length and rate of every segment that is not anchored, at the phase.
void GaitFollower::references(const ControlInput& in, double rate) {
  const double phase_rate = rate / c_.gait.period_s;
  for (int k = 0; k < n_; ++k) {
    const auto i = static_cast<std::size_t>(k);
    if (mode_[i] == Mode::searching) {
      ref_[i] = search_m_[i];
      ref_rate_[i] = search_m_[i] > c_.search_floor_m ? -c_.search_speed_mps : 0.0;
      floor_[i] = search_m_[i];
      continue;
    }
    const double floor = approaching(k, phase_) ? predicted_contact(k, in.x) : sensed_lc_[i];
    const double scale = (lmax_[i] - floor) / (lmax_[i] - lc_[i]);
    ref_[i] = lmax_[i] - (lmax_[i] - column(c_.gait.length_m, k, phase_)) * scale;
    ref_rate_[i] = slope(k, phase_) * phase_rate * scale;
    floor_[i] = std::min(floor, ref_[i]);
  }
  if (c_.closure) close_chains(in.length);
}

// Between two anchors the free lengths sum to the anchors' distance, whatever the
// references say: the mismatch is shared out by each segment's room to move (searching
// segments keep theirs).
void GaitFollower::close_chains(std::span<const double> length) {
  int left = -1;
  for (int k = 0; k < n_; ++k) {
    if (mode_[static_cast<std::size_t>(k)] != Mode::anchored) continue;
    if (left >= 0 && k > left + 1) {
      double actual = 0, wanted = 0, room = 0;
      for (int j = left + 1; j < k; ++j) {
        actual += length[static_cast<std::size_t>(j)];
        wanted += ref_[static_cast<std::size_t>(j)];
      }
      const double mismatch = actual - wanted;
      const auto give = [&](int j) {
        const auto i = static_cast<std::size_t>(j);
        if (mode_[i] == Mode::searching) return 0.0;
        return mismatch > 0 ? std::max(0.0, lmax_[i] - ref_[i]) : std::max(0.0, ref_[i] - floor_[i]);
      };
      for (int j = left + 1; j < k; ++j) room += give(j);
      if (room > 0) {
        const double share = std::clamp(mismatch / room, -1.0, 1.0);
        for (int j = left + 1; j < k; ++j) ref_[static_cast<std::size_t>(j)] += share * give(j);
      }
    }
    left = k;
  }
}

void GaitFollower::tick(const ControlInput& in, std::span<double> force_N) {
  sense(in);
  bool waiting = false;
  double narrowest = 1.0;  // the smallest share of the gait's length swing any segment has
  for (int k = 0; k < n_; ++k) {
    const auto i = static_cast<std::size_t>(k);
    // Late is past the predicted contact length with no wall; a segment short of it lags.
    waiting = waiting || (mode_[i] == Mode::searching && in.length[i] <= expected_m_[i]);
    narrowest = std::min(narrowest, (lmax_[i] - sensed_lc_[i]) / (lmax_[i] - lc_[i]));
  }
  const double rate = waiting ? 0.0 : std::min(c_.max_rate_scale, 1.0 / std::max(narrowest, 1e-3));
  references(in, rate);
  for (int k = 0; k < n_; ++k) {
    const auto i = static_cast<std::size_t>(k);
    double F;
    if (mode_[i] == Mode::anchored) {
      // Feedforward: the gait's force at this point of its stance (its landing force if the
      // wall came early), moved by the spring's static force at the sensed contact length.
      const bool early = approaching(k, phase_);
      const double p = early ? landing_[i] : phase_;
      const double feedforward =
          column(c_.gait.force_N, k, p) + static_force(sensed_lc_[i]) - static_force(lc_[i]);
      // What the gait's traction needs with the margin (its own N uses up to 0.95 of mu_s
      // N), not what is sensed: on a converging wall a harder press pushes the body back
      // by N r' and calls for more traction still.
      const double traction = std::abs(column(c_.gait.tangential_N, k, p));
      // On a wall as steep as the friction cone the wall's own axial push N r' uses it up:
      // such an anchor only keeps contact, and the anchors on flatter wall carry the body.
      const bool steep = std::abs(wall_slope(k)) > c_.steep_slope * c_.mu_static_estimate;
      const double wanted = early || steep ? 0.0
                                           : std::max(column(c_.gait.normal_N, k, p),
                                                      traction / (c_.friction_margin * c_.mu_static_estimate));
      correction_N_[i] += in.dt * c_.normal_gain_per_s * (in.mean_normal_N[i] - wanted) -
                          c_.slip_gain_N_per_m * std::abs(in.contact_shift_m[i]);
      F = std::clamp(feedforward + correction_N_[i], limits_.min_N, limits_.max_N);
      correction_N_[i] = F - feedforward;  // no wind-up against the force bounds
    } else {
      const double L = column(c_.gait.length_m, k, phase_);
      const double feedforward = column(c_.gait.force_N, k, phase_) + static_force(ref_[i]) - static_force(L);
      const double rate_now = in.v[i + 1] - in.v[i];
      F = feedforward + c_.length_gain_N_per_m * (ref_[i] - in.length[i]) +
          c_.rate_gain_N_s_per_m * (ref_rate_[i] - rate_now);
      F = std::clamp(F, limits_.min_N, limits_.max_N);
    }
    force_N[i] = F;
  }
  trace_[0] = phase_;
  for (std::size_t i = 0; i < static_cast<std::size_t>(n_); ++i) {
    trace_[1 + i] = static_cast<double>(static_cast<int>(mode_[i]));
    trace_[1 + n_ + i] = mode_[i] == Mode::anchored ? in.length[i] : ref_[i];
  }
  phase_ += rate * in.dt / c_.gait.period_s;
  phase_ -= std::floor(phase_);
}

std::vector<std::string> GaitFollower::trace_names() const {
  std::vector<std::string> names{"phase"};
  for (int i = 1; i <= n_; ++i) names.push_back("mode" + std::to_string(i));
  for (int i = 1; i <= n_; ++i) names.push_back("lref" + std::to_string(i) + "_m");
  return names;
}

}  // namespace wormtune
