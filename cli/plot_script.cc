#include "plot_script.h"

#include <spawn.h>
#include <sys/wait.h>

#include <filesystem>
#include <iostream>
#include <vector>

extern char** environ;

namespace wormtune::cli {

namespace {
constexpr const char* kPython = "/usr/bin/python3";  // Debian's, which has matplotlib
}

void run_plot_script(const char* script, const std::string& dir) {
  namespace fs = std::filesystem;
  if (!fs::exists(kPython)) {
    std::cerr << "warning: no plots: " << kPython << " not found (Debian: apt-get install python3-matplotlib)\n";
    return;
  }
  if (!fs::exists(script)) {
    std::cerr << "warning: no plots: " << script
              << " not found; run wormtune from the repository root, or the script by hand\n";
    return;
  }
  std::cout.flush();  // the script writes to the same stdout
  std::vector<std::string> args = {kPython, script, dir};
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  int status = 0;
  if (posix_spawn(&pid, kPython, nullptr, nullptr, argv.data(), environ) != 0 ||
      waitpid(pid, &status, 0) != pid || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    std::cerr << "warning: the plot script failed; the results in " << dir
              << " are complete, only plots are missing\n";
  }
}

}  // namespace wormtune::cli
