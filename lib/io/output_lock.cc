#include "io/output_lock.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <map>
#include <mutex>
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

}  // namespace

std::string OutputLock::shard_lock_name(std::size_t index, std::size_t count) {
  return ".wormtune.shard" + std::to_string(index) + "of" + std::to_string(count) + ".lock";
}

OutputLock::OutputLock(const fs::path& dir, const std::string& command, const std::string& name) {
  std::error_code error;
  fs::create_directories(dir, error);
  if (error) throw std::system_error(error, "cannot create the output directory '" + dir.string() + "'");
  // One entry per locked directory of this process, by its file identity (a directory
  // named two ways is one).
  static std::mutex mutex;
  static std::map<fs::path, std::weak_ptr<const int>> held;
  const fs::path key = fs::weakly_canonical(dir, error) / name;
  const std::lock_guard guard(mutex);
  if (auto fd = held[key].lock()) {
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
  held[key] = owned;
  fd_ = std::move(owned);
}

}  // namespace wormtune
