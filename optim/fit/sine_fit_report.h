// The paper's fit (section 5.1) of controller A to a controller's output, from force
// traces: one segment pooled over seeds (with each seed's own fit, for the spread), every
// segment's fit and phase (the wave along the body), and the controller-A config they
// make. What `wormtune fit-sine` reports, and what `reproduce` needs to fit A to our C.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "optim/fit/force_trace.h"
#include "optim/fit/sine_fit.h"
#include "wormtune/config.h"

namespace wormtune {

struct FitSineRequest {
  int segment = 6;                               // 1..n from the tail; the paper's 6th
  std::optional<std::array<double, 2>> window;   // [t0, t1] s; default_window otherwise
  FitOptions fit;
};

struct SegmentFit {
  int segment = 0;
  SineFit fit;
};

// The spread of a parameter over fits: mean, sample sd, min and max.
struct Spread {
  double mean = 0, sd = 0, min = 0, max = 0;
};

struct SineFitReport {
  int segment = 6;
  std::array<double, 2> window{};           // s, common to every trace
  std::vector<std::uint64_t> seeds;         // one per trace
  SineFit pooled;                           // the segment over every trace: shared A, b, c
  std::vector<SineFit> per_seed;            // each trace's own fit
  Spread A, b, c, f, b_over_A, c_over_A;    // over per_seed
  std::vector<SegmentFit> segments;         // every segment of the first trace
  Spread segments_A, segments_b, segments_c;  // over those
  WaveEstimate wave;                        // from the segments' phases
  SineConfig fitted;                        // controller A from the pooled fit and the wave
};

// Fits segment `request.segment` of every trace (one per seed, all of the same body) in the
// request's window, or the default one of the first trace (ending where the shortest trace
// ends); then every segment of the first trace, for the wave. `ramp` (the fitted config's
// ramp, and the default window's start) is source.controller.sine's. Throws FitInputError
// and FitFailure as the fit does.
SineFitReport fit_sine_report(std::span<const ForceTrace> traces, std::span<const std::uint64_t> seeds,
                              const SineConfig& ramp, const FitSineRequest& request);

// The source's config with controller A = report.fitted: `wormtune simulate` runs it.
Config fitted_sine_run_config(const Config& source, const SineFitReport& report);

// fit.json's content: every estimate with its standard error, b/A and c/A, R^2, RMSE, the
// window, the seeds' fits and spread, the segments' fits and phases, the wave, the config.
nlohmann::json to_json(const SineFitReport& report);

// fit_trace.csv, for the plot: t_s, F_N (the data of the fitted segment, first trace),
// fit_N (the fitted model), residual_N, over the window.
std::string fit_trace_csv(const SineFitReport& report, const ForceTrace& trace);

}  // namespace wormtune
