// Selection that does not reward the tuning seeds' luck: the best K distinct points of a
// search again on validation runs (other seeds, optionally other scenarios or draws), all
// in one batch, and the answer the best of them there.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include "optim/tune/objective.h"

namespace wormtune {

struct ValidatedPoint {
  std::size_t point = 0;                 // its place in the search's order (0: the start)
  const Evaluation* tuning = nullptr;    // on the tuning runs
  const Evaluation* validation = nullptr;
};

struct Validated {
  std::vector<ValidatedPoint> top;  // the best `top` by the tuning ranking, best first
  std::size_t chosen = 0;           // the best of them on validation (ties: the tuning rank)
};

// `points` are the search's distinct points in the order it asked them; `validation`
// evaluates them on the validation runs.
Validated validate(std::span<const Evaluation* const> points, std::size_t top, Objective& validation);

}  // namespace wormtune
