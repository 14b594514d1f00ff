// A shard of a job (--shard i/n): the i-th of n parts of a deterministic partition of its
// runs, for a Slurm job array whose tasks each run one part into the same output
// directory; the unsharded command then finds every run done and assembles the whole.
#pragma once

#include <cstddef>
#include <optional>
#include <string>

namespace wormtune {

struct Shard {
  std::size_t index = 1;  // 1..count
  std::size_t count = 1;
  // Whether the k-th run (0-based, in the job's order) is this shard's: every count-th, so
  // that each shard gets its share of every entry (entries differ in cost).
  bool holds(std::size_t k) const { return k % count == index - 1; }
};

// "3/8" -> {3, 8}; nullopt for anything else (i in 1..n, n >= 1).
std::optional<Shard> parse_shard(const std::string& text);

}  // namespace wormtune
