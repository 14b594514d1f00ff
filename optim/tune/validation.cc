#include "optim/tune/validation.h"

#include <algorithm>
#include <numeric>

namespace wormtune {

Validated validate(std::span<const Evaluation* const> points, std::size_t top, Objective& validation) {
  std::vector<std::size_t> order(points.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return better(*points[a], *points[b]); });
  order.resize(std::min(top, order.size()));
  std::vector<std::vector<double>> us;
  for (std::size_t i : order) us.push_back(points[i]->u);
  const std::vector<const Evaluation*> again = validation.evaluate_batch(us);
  Validated out;
  for (std::size_t r = 0; r < order.size(); ++r) out.top.push_back({order[r], points[order[r]], again[r]});
  for (std::size_t r = 1; r < out.top.size(); ++r) {
    if (better(*out.top[r].validation, *out.top[out.chosen].validation)) out.chosen = r;
  }
  return out;
}

}  // namespace wormtune
