#include "wormtune/run.h"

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

}  // namespace wormtune
