// The result files of a run: summary.json (the metrics), series.csv (the time series),
// config.resolved.yaml (the config that reruns it) and controller_trace.csv. Each file is
// written atomically: after a crash it is either complete or absent.
#pragma once

#include <filesystem>
#include <initializer_list>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "wormtune/config.h"
#include "wormtune/metrics.h"
#include "wormtune/run.h"

namespace wormtune {

// Writes `contents` to a temporary file beside `path`, syncs it to disk and renames it
// over `path`; creates the missing directories. The temporary files of `path` that killed
// writers left are removed. Throws std::system_error on failure.
void write_atomic(const std::filesystem::path& path, const std::string& contents);

// Removes the named files of an earlier job from `dir`: a job calls it as it starts, for
// the files it writes at its end, so that none of an earlier job's stays beside this
// one's when this one stops early or writes fewer (fit-sine --no-loop, no loop.json).
void remove_earlier_results(const std::filesystem::path& dir, std::initializer_list<const char*> names);

// Creates `dir` if it is missing and checks that files can be written there, so that a job
// finds out before it simulates rather than after. Throws std::system_error naming `dir`.
void prepare_output_dir(const std::filesystem::path& dir);

// The version of wormtune that writes the results, as in summary.json's wormtune_version.
const char* version();

// Every Summary field under its own name but the wall time (see write_results);
// std::nullopt becomes null.
nlohmann::json to_json(const Summary& summary);

// Reading a summary.json back: the number under `key`, or none (missing, null or not a number).
std::optional<double> json_number(const nlohmann::json& j, const char* key);
// A quantity per metre of COM travel; none without forward progress (standing still has no rate).
std::optional<double> per_metre(std::optional<double> value, std::optional<double> distance_m);

// `v` with `digits` decimals, as the result tables print numbers.
std::string fixed(double v, int digits);

// Run::series as CSV with a header row: t_s, com_m, the stored energies kinetic_J,
// spring_J, torsion_J, the ledger's terms from t = 0 (actuator_work_J, external_work_J,
// slip_loss_J, impact_loss_J, damper_loss_J, numerical_dissipation_J: the work in equals
// the change of the stored energies plus the losses, to round-off, at every row), then
// x0_m..x{n}_m (nodes), l1_m..l{n}_m,
// state1..state{n} (ContactState as 0-4), N1_N..N{n}_N, T1_N..T{n}_N, F1_N..F{n}_N
// (segments, per-wall forces). Numbers are written shortest-exact: they parse back to
// the same doubles.
std::string series_csv(const Run& run);
// Run::controller_trace as CSV: t_s, then value1..value{k}, one row per control tick.
std::string controller_trace_csv(const Run& run);
// controller.playback's force table and start state as wormtune/playback_table.h reads
// them, shortest-exact; the start state is "" without one.
std::string playback_forces_csv(const PlaybackConfig& playback);
std::string playback_start_csv(const PlaybackConfig& playback);
// controller.gait_follower's gait as wormtune/gait_table.h reads it (gait.csv), shortest-exact.
std::string gait_csv(const GaitReference& gait);

// Writes summary.json, series.csv, config.resolved.yaml and, if the controller traced
// anything, controller_trace.csv into `dir`; for controller.type playback also its force
// table and start state (playback_forces.csv, playback_start.csv), for gait_follower its gait
// (gait.csv), which the resolved config names. The resolved config names `dir` as its output.dir, so `wormtune simulate
// dir/config.resolved.yaml` redoes the same run there. summary.json, written last, lists
// the data files under "files" (bytes and checksum); timing.json holds the wall time,
// which differs between runs of one config. Returns summary.json's content.
nlohmann::json write_results(const std::filesystem::path& dir, const Config& config, const Run& run,
                             const Summary& summary);
// What write_results writes, by file name in the order it writes them (summary.json last);
// no contents: a stale file of that name is removed. The runner renders these where a run
// is simulated (another process, with MPI) and writes them where the job runs.
using ResultFiles = std::vector<std::pair<std::string, std::optional<std::string>>>;
ResultFiles result_files(const std::filesystem::path& dir, const Config& config, const Run& run,
                         const Summary& summary);
void write_result_files(const std::filesystem::path& dir, const ResultFiles& files);
// Whether the files a summary.json lists are in `dir` as they were written: none if so,
// else what differs ("series.csv is 100 bytes, its summary.json says 150578").
std::optional<std::string> check_result_files(const std::filesystem::path& dir, const nlohmann::json& summary);
// `config` as write_results writes its config.resolved.yaml into `dir`: output.dir is `dir`,
// and a playback names the copies of its table and start state there, D its gait's.
Config resolved_in(const std::filesystem::path& dir, const Config& config);
// The copies of the files `config` names, which a directory keeps beside the configs it
// writes so that they run wherever it moves: a playback's table and start state, D's gait
// (playback_forces.csv, playback_start.csv, gait.csv); no contents for those it names none of.
ResultFiles companion_files(const Config& config);
// `config` naming those copies in `dir` (relative paths count from the file that names them).
Config naming_copies(const Config& config, const std::filesystem::path& dir);
// ... but only where it names the files `base` names: one that names others keeps their paths.
Config naming_copies_of(const Config& config, const Config& base, const std::filesystem::path& dir);
// Writes the files with contents (write_atomic); leaves the names without.
void write_present(const std::filesystem::path& dir, const ResultFiles& files);

}  // namespace wormtune
