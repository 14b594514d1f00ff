#include "io/output_lock.h"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <map>
#include <mutex>
#include <stdexcept>
#include <system_error>

#include "wormtune/config_yaml.h"

namespace wormtune {
namespace fs = std::filesystem;

namespace {

void close_fd(const int* fd) {
  ::close(*fd);  // releases the flock
  delete fd;
}

// Who holds the lock, as the holder wrote it: "wormtune tune (pid 1234)".
std::string holder(int fd) {
  char text[256] = {};
  const ssize_t n = ::pread(fd, text, sizeof text - 1, 0);
  std::string who = n > 0 ? std::string(text, static_cast<std::size_t>(n)) : "";
  while (!who.empty() && (who.back() == '\n' || who.back() == ' ')) who.pop_back();
  return who.empty() ? "another wormtune (its pid not written yet)" : who;
}

// The lock files this process holds, by their canonical path, each kept open once however
// many locks of this process share it.
std::mutex g_mutex;
std::map<fs::path, std::weak_ptr<const int>> g_held;

// The directory the lock file `fd` (once `file`) is in now, as Linux's /proc names it; empty
// if that cannot be told.
fs::path moved_to(int fd, const fs::path& file) {
  std::error_code error;
  const fs::path now = fs::read_symlink("/proc/self/fd/" + std::to_string(fd), error);
  return error || now.filename() != file.filename() ? fs::path() : now.parent_path();
}

bool within(const fs::path& path, const fs::path& dir) {
  return std::mismatch(dir.begin(), dir.end(), path.begin(), path.end()).first == dir.end();
}

}  // namespace

void check_output_dir_kept(const fs::path& path) {
  const std::lock_guard guard(g_mutex);
  if (g_held.empty()) return;
  std::error_code error;
  fs::path target = fs::weakly_canonical(path, error);
  if (error) target = fs::absolute(path, error);
  for (const auto& [file, weak] : g_held) {
    const std::shared_ptr<const int> fd = weak.lock();
    struct stat held {}, named {};
    if (!fd || !within(target, file.parent_path()) || ::fstat(*fd, &held) != 0) continue;
    const fs::path dir = file.parent_path();
    const std::string name = path.filename().string();
    if (held.st_nlink == 0) {
      throw std::runtime_error(fs::exists(dir, error) ? file.string() + " was deleted while the job ran: not writing " +
                                                            name + " into a directory it no longer locks"
                                                      : "the output directory " + dir.string() +
                                                            " was deleted while the job ran: not creating it again to write " + name);
    }
    // Kept, but no longer at its name: the directory was moved (mv), or another put in its place.
    if (::stat(file.c_str(), &named) != 0 || named.st_dev != held.st_dev || named.st_ino != held.st_ino) {
      const fs::path now = moved_to(*fd, file);
      throw std::runtime_error("the output directory " + dir.string() + " was moved" +
                               (now.empty() ? "" : " to " + now.string()) + " while the job ran: not writing " + name +
                               " under its old name (to go on, resume the job with --out " +
                               (now.empty() ? "where it is now" : now.string()) + ")");
    }
  }
}

std::string OutputLock::shard_lock_name(std::size_t index, std::size_t count) {
  return ".wormtune.shard" + std::to_string(index) + "of" + std::to_string(count) + ".lock";
}

OutputLock::OutputLock(const fs::path& dir, const std::string& command, const std::string& name) {
  std::error_code error;
  fs::create_directories(dir, error);
  if (error) throw std::system_error(error, "cannot create the output directory '" + dir.string() + "'");
  // One entry per locked directory of this process, by its file identity (a directory
  // named two ways is one).
  const fs::path key = fs::weakly_canonical(dir, error) / name;
  const std::lock_guard guard(g_mutex);
  if (auto fd = g_held[key].lock()) {
    fd_ = std::move(fd);
    return;
  }
  const fs::path file = dir / name;
  const int fd = ::open(file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0666);
  if (fd < 0) throw std::system_error(errno, std::generic_category(), "cannot create the lock file " + file.string());
  auto owned = std::shared_ptr<const int>(new int(fd), close_fd);
  while (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    if (errno == EINTR) continue;
    if (errno == EWOULDBLOCK) {
      throw ConfigError(dir.string() + ": in use by " + holder(fd) +
                        ", which holds its lock file " + name +
                        "; two jobs must not write into one directory: wait for it to end, or use another --out");
    }
    throw std::system_error(errno, std::generic_category(), "cannot lock " + file.string());
  }
  const std::string who = "wormtune " + command + " (pid " + std::to_string(::getpid()) + ")\n";
  if (::ftruncate(fd, 0) != 0 || ::pwrite(fd, who.data(), who.size(), 0) != static_cast<ssize_t>(who.size())) {
    throw std::system_error(errno, std::generic_category(), "cannot write " + file.string());
  }
  g_held[key] = owned;
  fd_ = std::move(owned);
}

}  // namespace wormtune
