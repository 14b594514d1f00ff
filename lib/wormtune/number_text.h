// Numbers as text for files and messages.
#pragma once

#include <array>
#include <charconv>
#include <string>

namespace wormtune {

// Shortest text that reads back to the same double (std::to_chars).
inline std::string shortest(double x) {
  std::array<char, 32> buf{};
  return std::string(buf.data(), std::to_chars(buf.data(), buf.data() + buf.size(), x).ptr);
}

}  // namespace wormtune
