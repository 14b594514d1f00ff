// An exclusive lock on a job's output directory, so that two jobs never write into one
// (two tunings into one evaluations.csv would interleave their rows). It is an advisory
// flock(2) on DIR/.wormtune.lock, which the kernel releases when its holder ends in any
// way, a kill -9 included: no stale lock to clear by hand. The file names the holder's
// process id for the message of the one refused.
#pragma once

#include <cstddef>
#include <filesystem>
#include <memory>
#include <string>

namespace wormtune {

// Throws std::runtime_error if `path` lies in a directory this process holds locked and that
// directory was deleted since (its lock file with it) or moved (its lock file no longer at
// its name): a job does not create a removed or renamed --out again at its next write
// (write_atomic, prepare_output_dir and the evaluation logs ask before each).
void check_output_dir_kept(const std::filesystem::path& path);

class OutputLock {
 public:
  // Creates `dir` if it is missing and locks it for `command` ("tune", ...). Throws
  // ConfigError naming `dir` and the holder's pid if another process holds it, and
  // std::system_error if the lock file cannot be made. A directory this process holds
  // already is not locked again (a job's runs write under the job's lock). `file` is the
  // lock file's name: the shards of one job, which write into one directory at once (each
  // its own runs), each take a lock of their own (shard_lock_name).
  OutputLock(const std::filesystem::path& dir, const std::string& command, const std::string& file = kFileName);

  static constexpr const char* kFileName = ".wormtune.lock";
  // ".wormtune.shard2of8.lock": shard i of n's lock file.
  static std::string shard_lock_name(std::size_t index, std::size_t count);

 private:
  std::shared_ptr<const int> fd_;  // shared by the locks of one directory in this process
};

}  // namespace wormtune
