#include <algorithm>
#include <thread>

#include "commands.h"

namespace wormtune::cli {

CLI::Option* add_out_option(CLI::App* sub, std::string& out, const std::string& default_dir) {
  return sub->add_option("--out", out, "output directory (default: " + default_dir + ")")
      ->check(kNonEmptyDir)
      ->type_name("DIR");
}

CLI::Option* add_jobs_option(CLI::App* sub, int& jobs, const std::string& what) {
  return sub->add_option("--jobs", jobs, what + ", 1 to 1024 (default: the number of cores, " +
                                             std::to_string(default_jobs()) + " here)")
      ->check(CLI::Range(1, 1024).description(""))
      ->type_name("N");
}

int default_jobs() { return static_cast<int>(std::max(1u, std::thread::hardware_concurrency())); }

}  // namespace wormtune::cli
