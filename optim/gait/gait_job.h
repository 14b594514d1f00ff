// `wormtune gait JOB.yaml`: the job file, and running it (solve, check, replay, write).
#pragma once

#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "optim/gait/gait_problem.h"
#include "optim/gait/ipopt_adapter.h"
#include "wormtune/config.h"

namespace wormtune {

struct GaitJob {
  std::string name = "gait";       // results/gait/<name>/ unless --out says otherwise
  Config model;                    // body, friction, contact and sim of the replay (config keys)
  GaitSpec spec;
  std::vector<double> sweep_speeds_mps;  // non-empty: one min-effort gait per speed
  int replay_periods = 5;
  int samples_per_period = 0;      // 0: one per control period of the replay (sim.control_dt_s)
  // The starts besides the kinematic profile: its perturbations (seeds 1..), and a simulated
  // cycle of controller A (optim/gait/gait_starts.h). The best solution is kept.
  int perturbed_starts = 0;
  bool controller_start = false;
  IpoptOptions ipopt;
  // Under MPI, the seconds a run (a replay, controller A's cycle) may take before it is
  // abandoned and the job ends (given: it replaces --run-time-limit's default; the option
  // overrides it). No result holds it.
  std::optional<double> run_time_limit_s;
};

// Reads and validates a job, after the overrides `sets` ("dotted.key=value", the value read
// as YAML, as tune's --set; model.* reach the model's config keys); throws ConfigError
// naming the file, line and dotted key, or the --set it is about. The name defaults to the
// job file's stem (`name` for a text).
GaitJob load_gait_job(const std::filesystem::path& file, const std::vector<std::string>& sets = {});
GaitJob parse_gait_job(const std::string& yaml, const std::string& origin, const std::vector<std::string>& sets = {},
                       const std::string& name = "gait");

// The job's text of every key, for --help and for gait.json.
const char* gait_job_reference();

struct GaitOutcome {
  bool solved = true;              // every Ipopt solve succeeded
  bool replayed = true;            // every replay ran to its end
  std::vector<std::string> lines;  // one line per gait for the terminal
  std::vector<std::string> failed;  // per unsolved gait: Ipopt's status and its gait.json
};

// A sweep's directory names, one per speed: v0.030 with the fewest decimals (at least 3)
// that keep distinct speeds apart (0.03 and 0.0304: v0.0300, v0.0304), else the
// shortest exact form; distinct for distinct speeds.
std::vector<std::string> sweep_dir_names(const std::vector<double>& speeds_mps);

// Runs the job into `dir`: one gait, or one per sweep speed in dir/v<speed>/ and the Pareto
// front in dir/pareto.json. `progress` gets a line per solve, and Ipopt's progress every
// ipopt.progress_every_s of a solve.
GaitOutcome run_gait_job(const GaitJob& job, const std::filesystem::path& dir,
                         const std::function<void(const std::string&)>& progress);

}  // namespace wormtune
