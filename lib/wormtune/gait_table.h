// The gait file of controller.gait_follower: one period of a gait as `wormtune gait` writes
// it (gait.csv), read strictly like the playback files (a problem is a ConfigError at the
// CSV's line, under the config key that names it):
//
//   t_s, l1_m..ln_m, x0_m..xn_m, F1_N..Fn_N, N1_N..Nn_N, T1_N..Tn_N, contact1..contactn
//
// one row per sample of one period, row r at t = r period / rows (the period is rows times
// the second row's t_s). A gait.json names the gait.csv beside it, and its period_s and
// schedule.segments must agree with it.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "wormtune/config.h"

namespace wormtune {

// The gait at `path` (gait.csv, or a gait.json beside one): lengths in (0, 2 l0), forces
// within +-max_force_N, contact flags 0 or 1, each segment on the wall over one interval of
// the period, and periodic (the step from the last row back to the first is no larger than
// the other steps). Its start is the state at row 0, its anchors sticking where they are and
// the velocities from a second-order difference.
GaitReference read_gait_reference(const std::filesystem::path& path, double l0, double max_force_N,
                                  const std::string& named_at, const std::string& key);

// Controller D's start: the gait's state at row 0 moved by body.start_m, laid out as
// PlaybackConfig::start.
std::vector<double> gait_follower_start(const Config& config);

// The file's columns for a body of n segments.
std::vector<std::string> gait_columns(int n);

}  // namespace wormtune
