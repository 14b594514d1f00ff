// A worker's reply to a batch of the MPI pool (optim/run/mpi_pool.cc) as the bytes of its
// messages. No MPI here: the size rule is tested without it.
#pragma once

#include <climits>
#include <cstddef>
#include <cstdint>
#include <vector>

#include <nlohmann/json.hpp>

namespace wormtune {

// An MPI message's size is an int: at most 2 GiB.
constexpr std::size_t kMaxMessageBytes = INT_MAX;

// `reply` ({"runs": [...], "interrupted": b} or {"fatal": why}, the runs as the batch's
// {"i", ...}) as CBOR messages of at most `max_bytes` each: one, unless a batch's files or
// records outgrow a message; then several, each {"runs": [...], "more": true} but the last
// (which says "interrupted", and "late" if a run was). A run too large for a message alone
// makes the reply {"fatal": ...} naming it (by its title in `batch`) and its size: rank 0
// reports that as the rank's error, where a send of over 2 GiB threw and the worker ended
// without a word.
std::vector<std::vector<std::uint8_t>> reply_messages(nlohmann::json reply, const nlohmann::json& batch,
                                                      std::size_t max_bytes = kMaxMessageBytes);

}  // namespace wormtune
