// Checksums of what wormtune wrote, so that what it reads back is checked, not believed:
// FNV-1a (64 bit) as 16 hex digits. Not cryptographic: it finds truncations, edits and
// torn writes, not a forger.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

namespace wormtune {

std::string checksum(std::string_view bytes);
// The checksum of a file's bytes; none if it cannot be read or is not a regular file.
std::optional<std::string> file_checksum(const std::filesystem::path& file);

}  // namespace wormtune
