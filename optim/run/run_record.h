// A run's whole record (wormtune/run.h) as JSON, for a process that simulates a run and
// hands it back to the one that reads it (an MPI rank, optim/run/mpi_pool.cc): every field,
// every number as its double (CBOR keeps the bits, NaN and infinities too), so the record
// read back is the one simulated.
#pragma once

#include <nlohmann/json.hpp>

#include "wormtune/run.h"

namespace wormtune {

nlohmann::json run_to_json(const Run& run);
// Throws nlohmann::json's exceptions on a record of another shape.
Run run_from_json(const nlohmann::json& j);

}  // namespace wormtune
