#include "plot_script.h"

#include <spawn.h>
#include <sys/wait.h>

#include <filesystem>
#include <iostream>
#include <vector>

extern char** environ;

namespace wormtune::cli {

namespace {

namespace fs = std::filesystem;
constexpr const char* kPython = "/usr/bin/python3";  // Debian's, which has matplotlib

// Where the scripts may be: beside the installed executable, then the source tree.
std::vector<fs::path> script_dirs() {
  std::vector<fs::path> dirs;
  std::error_code error;
  const fs::path exe = fs::read_symlink("/proc/self/exe", error);
  if (!error) dirs.push_back(exe.parent_path() / WORMTUNE_SCRIPTS_FROM_BINDIR);
  dirs.push_back(WORMTUNE_SOURCE_SCRIPTS_DIR);
  return dirs;
}

}  // namespace

void run_plot_script(const std::string& name, const std::string& dir) {
  if (!fs::exists(kPython)) {
    std::cerr << "warning: no plots: " << kPython
              << " not found (Debian: apt-get install python3-matplotlib)\n";
    return;
  }
  std::string script;
  std::string looked;
  for (const fs::path& d : script_dirs()) {
    const fs::path candidate = (d / name).lexically_normal();
    if (fs::exists(candidate)) {
      script = candidate.string();
      break;
    }
    looked += (looked.empty() ? "" : ", ") + candidate.string();
  }
  if (script.empty()) {
    std::cerr << "warning: no plots: " << name << " not found (looked for " << looked
              << "); the results are complete\n";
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
