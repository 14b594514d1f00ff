#include "optim/run/pool_reply.h"

#include <cstdio>
#include <string>
#include <utility>

namespace wormtune {
namespace {

using nlohmann::json;

// A part's frame ({"runs": [...], "more": true}) beside its runs' bytes: well within this.
constexpr std::size_t kFrameBytes = 64;

std::string size_text(std::size_t bytes) {
  char text[64];
  std::snprintf(text, sizeof text, "%zu bytes (%.2f GiB)", bytes, static_cast<double>(bytes) / (1u << 30));
  return text;
}

std::string title_of(const json& batch, const json& index) {
  for (const json& spec : batch.at("runs")) {
    if (spec.at("i") == index) return spec.at("title").get<std::string>();
  }
  return "run " + index.dump();
}

}  // namespace

std::vector<std::vector<std::uint8_t>> reply_messages(json reply, const json& batch, std::size_t max_bytes) {
  std::vector<std::uint8_t> whole = json::to_cbor(reply);
  if (whole.size() <= max_bytes || !reply.contains("runs")) return {std::move(whole)};
  whole = {};
  std::vector<json> parts(1, json::array());
  std::size_t part_bytes = kFrameBytes;
  for (json& run : reply.at("runs")) {
    const std::size_t bytes = json::to_cbor(run).size();
    if (bytes + kFrameBytes > max_bytes) {
      return {json::to_cbor(json{{"fatal", "its result for '" + title_of(batch, run.at("i")) + "' is " +
                                               size_text(bytes) + ", more than an MPI message holds (" +
                                               size_text(max_bytes) + "): its result files or record are too "
                                               "large; run it without MPI, or record less (output.every_s)"}})};
    }
    if (part_bytes + bytes > max_bytes) {
      parts.push_back(json::array());
      part_bytes = kFrameBytes;
    }
    parts.back().push_back(std::move(run));
    part_bytes += bytes;
  }
  std::vector<std::vector<std::uint8_t>> messages;
  for (std::size_t k = 0; k < parts.size(); ++k) {
    json part = {{"runs", std::move(parts[k])}};
    if (k + 1 < parts.size()) {
      part["more"] = true;
    } else {
      part["interrupted"] = reply.value("interrupted", false);
      if (reply.contains("late")) part["late"] = reply["late"];
    }
    messages.push_back(json::to_cbor(part));
  }
  return messages;
}

}  // namespace wormtune
