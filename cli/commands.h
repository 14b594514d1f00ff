// The subcommands of the wormtune tool. Each lives in its own cmd_<name>.cc: it registers
// its options on the top-level app and returns what to run when the user chooses it.
// A new command: write cmd_<name>.cc with add_<name>_command, declare it below and add it
// to the list in main.cc.
#pragma once

#include <functional>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>

namespace wormtune::cli {

// Exit codes of every subcommand.
enum ExitCode : int {
  kExitOk = 0,
  kExitError = 1,      // anything unexpected, e.g. a result file that cannot be written
  kExitUsage = 2,      // bad arguments or an invalid config
  kExitRunFailed = 3,  // the simulation stopped with a status other than ok
  kExitInterrupted = 130,  // stopped by SIGINT or SIGTERM (128 + SIGINT); rerun to resume
};

struct Command {
  const CLI::App* app;      // the subcommand, to tell whether it was chosen
  std::function<int()> run;  // does the work after parsing; returns an ExitCode
};

// An output directory option's check: "" would silently mean the default.
inline const CLI::Validator kNonEmptyDir(
    [](const std::string& value) { return value.empty() ? std::string("must not be empty") : std::string(); },
    "");

// The options every command spells the same way: "--out DIR  output directory (default:
// `default_dir`)" and "--jobs N  ... in 1..1024 (default: the number of cores)".
CLI::Option* add_out_option(CLI::App* sub, std::string& out, const std::string& default_dir);
CLI::Option* add_jobs_option(CLI::App* sub, int& jobs, const std::string& what);
// The number of cores, at least 1: --jobs' default.
int default_jobs();

// The per-run time limit under MPI: --run-time-limit if given (main sets it here), else a
// job's run_time_limit_s, else this default.
constexpr double kDefaultRunTimeLimit_s = 600;
std::optional<double>& run_time_limit_option();
// Sets the runner's limit from them; a command with a job file (a plan, a tuning, sweep
// or gait job) passes its key.
void use_run_time_limit(std::optional<double> job_limit_s);

Command add_simulate_command(CLI::App& app);
Command add_bench_command(CLI::App& app);
Command add_shc_analyze_command(CLI::App& app);
Command add_reproduce_command(CLI::App& app);
Command add_gait_command(CLI::App& app);
Command add_compare_command(CLI::App& app);
Command add_fit_sine_command(CLI::App& app);
Command add_tune_command(CLI::App& app);
Command add_config_command(CLI::App& app);
Command add_sweep_command(CLI::App& app);

}  // namespace wormtune::cli
