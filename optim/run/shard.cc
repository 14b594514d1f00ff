#include "optim/run/shard.h"

#include <charconv>

namespace wormtune {

std::optional<Shard> parse_shard(const std::string& text) {
  Shard shard;
  const char* end = text.data() + text.size();
  const auto [slash, e1] = std::from_chars(text.data(), end, shard.index);
  if (e1 != std::errc{} || slash == end || *slash != '/') return std::nullopt;
  const auto [last, e2] = std::from_chars(slash + 1, end, shard.count);
  if (e2 != std::errc{} || last != end || shard.count < 1 || shard.index < 1 || shard.index > shard.count) {
    return std::nullopt;
  }
  return shard;
}

}  // namespace wormtune
