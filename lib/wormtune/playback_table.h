// The files of controller.playback: a force table and a start state, as CSV with a header
// row. They are read strictly (a problem is a ConfigError at the CSV's line, under the
// config key that names the file); io/results.h writes them shortest-exact, so that the
// copies a run writes beside its config.resolved.yaml rerun it bit for bit.
//
//   force table   t_s,F1_N,...,Fn_N; one row per sample of one period, row r at
//                 t = r period_s / rows (the controller interpolates linearly between rows
//                 and from the last back to the first)
//   start state   x0_m..xn_m,v0_mps..vn_mps,mode1..moden,anchor1_m..anchorn_m,N1_N..Nn_N,
//                 T1_N..Tn_N; one row: node positions and velocities, and per segment its
//                 contact state (0-4 as series.csv's), the point a sticking contact holds,
//                 and its per-wall forces of the last step
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "wormtune/config.h"
#include "wormtune/stepper.h"

namespace wormtune {

// The force rows of the table at `path`, each force within +-max_force_N; with period_s > 0
// the t_s column must be the grid r period_s / rows. `named_at` (the config's "file:line")
// and `key` place the errors.
std::vector<std::vector<double>> read_playback_forces(const std::filesystem::path& path, double period_s,
                                                      double max_force_N, const std::string& named_at,
                                                      const std::string& key);
// The start state at `path`, laid out as PlaybackConfig::start.
std::vector<double> read_playback_start(const std::filesystem::path& path, const std::string& named_at,
                                        const std::string& key);

// The files' columns for a body of n segments.
std::vector<std::string> playback_force_columns(int n);
std::vector<std::string> playback_start_columns(int n);

// PlaybackConfig::start as the body state a run starts from, and back.
BodyState playback_start_state(const PlaybackConfig& playback);
std::vector<double> playback_start_values(const BodyState& state);

}  // namespace wormtune
