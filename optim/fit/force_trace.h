// The actuator forces of a run, per segment, as the sine fit reads them: from a Run in
// memory (every control tick) or from a run directory (series.csv's F{i}_N columns, at
// output.every_s; or controller_trace.csv where it holds F{i}_N columns).
//
// Segments are numbered i = 1..n from the tail, as series.csv's F{i}_N columns and eq. 6's
// i (SineController): segment 6 is F6_N.
//
// Timing: a row at t holds the force the controller set at the tick t - control_dt_s and
// held over the period that ends at t (simulate.cc records the period just finished). The
// trace dates each force by its tick, t - control_dt_s, so that a run of controller A gives
// back eq. 6 exactly; the row at t = 0 (before any tick) is dropped.
#pragma once

#include <array>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "optim/fit/sine_fit.h"
#include "wormtune/config.h"
#include "wormtune/run.h"

namespace wormtune {

struct ForceTrace {
  std::string origin;                  // where it came from, for messages
  std::vector<double> t;               // s, increasing: the tick that set each force
  std::vector<std::vector<double>> F;  // F[i - 1]: segment i's force, N
  int segments() const { return static_cast<int>(F.size()); }
  // Segment i's samples with t0 <= t <= t1. Throws FitInputError (bad_option) for a
  // segment outside 1..n.
  TraceView window(int segment, double t0, double t1) const;
};

// Throws FitInputError (bad_option) unless 1 <= segment <= segments.
void check_segment(int segment, int segments);

// Every control tick of a run.
ForceTrace force_trace(const Run& run, const Config& config);

// A run directory: its config.resolved.yaml (which load_config reads, for the body, the
// control period and the controller to compare with), and its forces.
struct RunDirectory {
  Config config;
  ForceTrace trace;
};
// Throws FitInputError: not_a_run (no such directory, no config.resolved.yaml, neither CSV
// file), missing_column (naming the file and the column), non_finite (a NaN or an
// unreadable number, naming the file, the row and the column), bad_time (a time that does
// not increase, naming the line). CRLF line ends are read as LF.
RunDirectory read_run_directory(const std::filesystem::path& dir);

// The default window: from two periods after the ramp (controller.sine.ramp_s) to the end.
// The period is estimate_frequency's over everything after the ramp.
std::array<double, 2> default_window(const ForceTrace& trace, int segment, double ramp_s);

}  // namespace wormtune
