// One run: the body under a controller in the pipe, from rest, until sim.duration_s or
// until the head leaves the pipe. Pure: (config, seed) -> Run, safe to call from many
// threads at once.
#pragma once

#include <functional>

#include "wormtune/config.h"
#include "wormtune/controller.h"
#include "wormtune/model.h"
#include "wormtune/run.h"
#include "wormtune/stepper.h"

namespace wormtune {

struct SimulateOptions {
  // Called about every simulated second with the current time; for progress output.
  std::function<void(double t)> progress;
  bool record_series = true;     // keep the time series at output.every_s
  // Where the body starts; null: at rest, every segment at body.initial_length_m (e.g. a
  // replayed gait starts on its trajectory, its anchors sticking).
  const BodyState* initial_state = nullptr;
  // A run whose record (Run::record_bytes) and the text it is written as (series.csv,
  // controller_trace.csv: Run::series_text_bytes, trace_text_bytes) outgrow this stops with
  // memory_limit, rather than the machine running out of memory while it runs or while its
  // results are written: 4 GiB is some 2.4 simulated hours of the paper body at 1 ms.
  std::size_t max_record_bytes = std::size_t{4} << 30;
};

// Control periods a run of sim.duration_s lasts: the duration rounded up to whole periods
// (at least one).
long control_ticks(const SimConfig& sim);

// Control ticks between time-series samples: output.every_s rounded to a whole number of
// control periods, at least one (samples are taken at ticks).
long sample_every_ticks(const Config& config);

Run simulate(const Model& model, const Config& config, Controller& controller,
             const SimulateOptions& options = {});
// The controller config.controller.type names; a playback with a start state, and a gait
// follower (on its gait, at body.start_m), start there (unless options.initial_state says
// otherwise).
Run simulate(const Config& config, const SimulateOptions& options = {});

}  // namespace wormtune
