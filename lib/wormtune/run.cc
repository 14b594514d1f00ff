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
  }
  return "unknown";  // not a RunStatus value: a corrupt Run
}

double ledger_tolerance_J(double work_J, double stored_at_start_J, double springs_scale_J, long steps) {
  const double roundoff = 16.0 * std::numeric_limits<double>::epsilon() * springs_scale_J *
                          std::sqrt(static_cast<double>(std::max(steps, 1L)));
  return kLedgerTolerance * std::max(std::abs(work_J), stored_at_start_J) + roundoff;
}

}  // namespace wormtune
