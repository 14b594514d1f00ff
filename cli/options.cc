#include <algorithm>
#include <thread>

#ifdef __linux__
#include <sched.h>
#endif

#include "commands.h"
#include "optim/run/runner.h"

namespace wormtune::cli {

CLI::Option* add_out_option(CLI::App* sub, std::string& out, const std::string& default_dir) {
  return sub->add_option("--out", out, "output directory (default: " + default_dir + ")")
      ->check(kNonEmptyDir)
      ->type_name("DIR");
}

CLI::Option* add_jobs_option(CLI::App* sub, int& jobs, const std::string& what) {
  return sub->add_option("--jobs", jobs, what + ", 1 to 1024 (default: the cores it may run on, " +
                                             std::to_string(default_jobs()) + " here)")
      ->check(CLI::Range(1, 1024).description(""))
      ->type_name("N");
}

// The cores this process may run on: taskset, Slurm's and mpirun's binding narrow the
// machine's (hardware_concurrency counts every core).
int default_jobs() {
#ifdef __linux__
  cpu_set_t allowed;
  if (sched_getaffinity(0, sizeof allowed, &allowed) == 0) return std::max(1, CPU_COUNT(&allowed));
#endif
  return static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

std::optional<double>& run_time_limit_option() {
  static std::optional<double> given;
  return given;
}

void use_run_time_limit(std::optional<double> job_limit_s) {
  set_run_time_limit(run_time_limit_option().value_or(job_limit_s.value_or(kDefaultRunTimeLimit_s)));
}

}  // namespace wormtune::cli
