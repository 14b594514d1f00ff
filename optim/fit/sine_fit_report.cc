// The fit of controller A to a controller's forces (sine_fit_report.h).
#include "optim/fit/sine_fit_report.h"

#include <algorithm>
#include <charconv>
#include <cmath>

namespace wormtune {
namespace {

using nlohmann::json;

Spread spread(const std::vector<double>& v) {
  Spread s;
  if (v.empty()) return s;
  const double n = static_cast<double>(v.size());
  for (double x : v) s.mean += x / n;
  double ss = 0;
  for (double x : v) ss += (x - s.mean) * (x - s.mean);
  s.sd = v.size() > 1 ? std::sqrt(ss / (n - 1)) : 0.0;
  const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
  s.min = *lo;
  s.max = *hi;
  return s;
}

template <class Get>
Spread spread_of(const std::vector<SineFit>& fits, Get get) {
  std::vector<double> v;
  for (const SineFit& f : fits) v.push_back(get(f));
  return spread(v);
}

json to_json(const Estimate& e) { return {{"value", e.value}, {"se", e.se}}; }
json to_json(const Spread& s) { return {{"mean", s.mean}, {"sd", s.sd}, {"min", s.min}, {"max", s.max}}; }

// One fit's estimates; with its phases (one per trace) when asked.
json to_json(const SineFit& f) {
  json phases = json::array(), rates = json::array();
  for (const Estimate& p : f.phi) phases.push_back(to_json(p));
  for (const Estimate& r : f.f_trace) rates.push_back(to_json(r));
  return {{"A_N", to_json(f.A)},
          {"b_N", to_json(f.b)},
          {"c_N", f.clip_active ? to_json(f.c) : json()},
          {"clip_active", f.clip_active},
          {"f_Hz", to_json(f.f)},
          {"f_per_trace_Hz", rates},
          {"phi_rad", phases},
          {"b_over_A", f.b_over_A()},
          {"c_over_A", f.clip_active ? json(f.c_over_A()) : json()},
          {"r2", f.r2},
          {"rmse_N", f.rmse_N},
          {"samples", f.samples},
          {"clipped_samples", f.clipped_samples},
          {"iterations", f.iterations}};
}

// A fit of one trace's segment; an error names them.
SineFit fit_segment(const TraceView& v, const FitOptions& options, int segment, std::uint64_t seed) {
  try {
    return fit_clipped_sine(v.t, v.F, options);
  } catch (const FitInputError& e) {
    throw FitInputError(e.kind(), "segment " + std::to_string(segment) + ", seed " + std::to_string(seed) + ": " +
                                      e.what());
  }
}

}  // namespace

SineFitReport fit_sine_report(std::span<const ForceTrace> traces, std::span<const std::uint64_t> seeds,
                              const SineConfig& ramp, const FitSineRequest& request) {
  if (traces.empty() || traces.size() != seeds.size())
    throw std::invalid_argument("fit_sine_report: one seed per trace, at least one");
  SineFitReport r;
  r.segment = request.segment;
  r.seeds.assign(seeds.begin(), seeds.end());
  if (request.window) {
    r.window = *request.window;
  } else {
    r.window = default_window(traces[0], request.segment, ramp.ramp_s);
    for (const ForceTrace& t : traces) r.window[1] = std::min(r.window[1], t.t.empty() ? 0.0 : t.t.back());
  }
  std::vector<TraceView> views;
  for (const ForceTrace& t : traces) views.push_back(t.window(request.segment, r.window[0], r.window[1]));
  for (std::size_t k = 0; k < views.size(); ++k)
    r.per_seed.push_back(fit_segment(views[k], request.fit, request.segment, seeds[k]));
  r.pooled = fit_clipped_sine_pooled(views, request.fit);
  r.A = spread_of(r.per_seed, [](const SineFit& f) { return f.A.value; });
  r.b = spread_of(r.per_seed, [](const SineFit& f) { return f.b.value; });
  r.c = spread_of(r.per_seed, [](const SineFit& f) { return f.c.value; });
  r.f = spread_of(r.per_seed, [](const SineFit& f) { return f.f.value; });
  r.b_over_A = spread_of(r.per_seed, [](const SineFit& f) { return f.b_over_A(); });
  r.c_over_A = spread_of(r.per_seed, [](const SineFit& f) { return f.c_over_A(); });

  // The other segments start at the fitted segment's frequency: one body, one SHC rate.
  std::vector<SineFit> segment_fits;
  std::vector<double> phases;
  FitOptions at_rate = request.fit;
  at_rate.frequency_start_Hz = r.per_seed[0].f.value;
  for (int i = 1; i <= traces[0].segments(); ++i) {
    const TraceView v = traces[0].window(i, r.window[0], r.window[1]);
    SineFit fit = i == request.segment ? r.per_seed[0] : fit_segment(v, at_rate, i, seeds[0]);
    phases.push_back(fit.phi[0].value);
    segment_fits.push_back(fit);
    r.segments.push_back({i, std::move(fit)});
  }
  r.segments_A = spread_of(segment_fits, [](const SineFit& f) { return f.A.value; });
  r.segments_b = spread_of(segment_fits, [](const SineFit& f) { return f.b.value; });
  r.segments_c = spread_of(segment_fits, [](const SineFit& f) { return f.c.value; });
  r.wave = waves_from_phases(phases, traces[0].segments());
  r.fitted = fitted_sine_config(r.pooled, r.wave.waves, ramp);
  return r;
}

Config fitted_sine_run_config(const Config& source, const SineFitReport& report) {
  Config c = source;
  c.controller.type = "sine";
  c.controller.sine = report.fitted;
  return c;
}

json to_json(const SineFitReport& r) {
  json seeds = json::array();
  for (std::size_t k = 0; k < r.seeds.size(); ++k) {
    json s = to_json(r.per_seed[k]);
    s["seed"] = r.seeds[k];
    seeds.push_back(s);
  }
  json segments = json::array();
  for (std::size_t i = 0; i < r.segments.size(); ++i) {
    json s = to_json(r.segments[i].fit);
    s["segment"] = r.segments[i].segment;
    s["phi_unwrapped_rad"] = r.wave.unwrapped[i];
    segments.push_back(s);
  }
  const SineConfig& a = r.fitted;
  return {{"model", "F(t) = min(c, A sin(2 pi f t + phi) + b), exact active branch"},
          {"segment", r.segment},
          {"window_s", r.window},
          {"fit", to_json(r.pooled)},
          {"seeds", seeds},
          {"spread_over_seeds",
           {{"A_N", to_json(r.A)}, {"b_N", to_json(r.b)}, {"c_N", to_json(r.c)}, {"f_Hz", to_json(r.f)},
            {"b_over_A", to_json(r.b_over_A)}, {"c_over_A", to_json(r.c_over_A)}}},
          {"segments", segments},
          {"spread_over_segments",
           {{"A_N", to_json(r.segments_A)}, {"b_N", to_json(r.segments_b)}, {"c_N", to_json(r.segments_c)}}},
          {"waves", r.wave.waves},
          {"wave_direction", r.wave.waves > 0 ? "toward the tail (forward gait)" : "toward the head"},
          {"paper", {{"A_N", 70.0}, {"b_N", 7.5}, {"c_N", 50.0}, {"f_Hz", 0.95}, {"b_over_A", 0.10}, {"c_over_A", 0.70}}},
          {"fitted_sine",
           {{"amplitude_N", a.amplitude_N}, {"offset_N", a.offset_N}, {"clip_N", a.clip_N},
            {"frequency_Hz", a.frequency_Hz}, {"waves", a.waves}}}};
}

std::string fit_trace_csv(const SineFitReport& report, const ForceTrace& trace) {
  const TraceView v = trace.window(report.segment, report.window[0], report.window[1]);
  const ClippedSine model = report.pooled.model(0);
  std::string out = "t_s,F_N,fit_N,residual_N\n";
  auto add = [&out](double x, char end) {
    char buf[32];
    out.append(buf, std::to_chars(buf, buf + sizeof buf, x).ptr);
    out += end;
  };
  for (std::size_t i = 0; i < v.t.size(); ++i) {
    const double m = model(v.t[i]);
    add(v.t[i], ',');
    add(v.F[i], ',');
    add(m, ',');
    add(v.F[i] - m, '\n');
  }
  return out;
}

}  // namespace wormtune
