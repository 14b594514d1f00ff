#include "wormtune/run.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace wormtune {

const char* to_string(RunStatus s) {
  switch (s) {
    case RunStatus::ok: return "ok";
    case RunStatus::solver_failure: return "solver_failure";
    case RunStatus::length_limit: return "length_limit";
    case RunStatus::non_finite: return "non_finite";
    case RunStatus::energy_ledger: return "energy_ledger";
    case RunStatus::memory_limit: return "memory_limit";
  }
  return "unknown";  // not a RunStatus value: a corrupt Run
}

std::size_t Run::record_bytes() const {
  const auto n = static_cast<std::size_t>(ticks.segments);
  const std::size_t per_tick = (5 + 2 * n) * sizeof(double) +
                               (controller_trace.empty() ? 0
                                                         : sizeof(std::vector<double>) +
                                                               controller_trace.front().size() * sizeof(double));
  const std::size_t per_sample = sizeof(Sample) + (5 * n + 1) * sizeof(double) + n * sizeof(ContactState);
  return ticks.t.size() * per_tick + series.size() * per_sample;
}

namespace {
// The most a number takes in a result CSV: its shortest form that parses back (at most 24
// characters, as -2.2250738585072014e-308) and a separator.
constexpr std::size_t kNumberText = 25;
}  // namespace

std::size_t Run::series_text_bytes() const {
  // A row: 12 + 5n numbers and n one-digit contact states; the header is no longer.
  const auto n = static_cast<std::size_t>(ticks.segments);
  return (series.size() + 1) * ((12 + 5 * n) * kNumberText + 2 * n);
}

std::size_t Run::trace_text_bytes() const {
  if (controller_trace.empty()) return 0;
  std::size_t header = 4;  // "t_s" and its separator
  for (const std::string& name : controller_trace_names) header += name.size() + 1;
  return header + controller_trace.size() * (1 + controller_trace.front().size()) * kNumberText;
}

double ledger_tolerance_J(double work_J, double stored_at_start_J, double springs_scale_J, long steps) {
  const double roundoff = 16.0 * std::numeric_limits<double>::epsilon() * springs_scale_J *
                          std::sqrt(static_cast<double>(std::max(steps, 1L)));
  return kLedgerTolerance * std::max(std::abs(work_J), stored_at_start_J) + roundoff;
}

}  // namespace wormtune
