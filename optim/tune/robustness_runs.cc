#include "optim/tune/robustness_runs.h"

#include <algorithm>
#include <charconv>
#include <numeric>
#include <set>
#include <sstream>

#include "io/results.h"
#include "optim/tune/evaluation_log.h"
#include "wormtune/number_text.h"

namespace wormtune {
namespace {

std::string header() {
  std::string h = "evaluation,point,run,scenario,seed,success,status,distance_m,progress";
  for (std::size_t m = 0; m < kMetricCount; ++m) h += std::string(",") + to_string(static_cast<Metric>(m));
  return h + ",failure\n";
}

std::string cell(const std::optional<double>& x) { return x ? shortest(*x) : ""; }

std::size_t runs_of(const Evaluation& e) {
  return std::accumulate(e.scenarios.begin(), e.scenarios.end(), std::size_t{0},
                         [](std::size_t n, const ScenarioResult& s) { return n + static_cast<std::size_t>(s.runs); });
}

}  // namespace

RobustnessRuns::RobustnessRuns(std::filesystem::path file) : file_(std::move(file)) {
  const auto text = read_text(file_);
  if (!text || !text->starts_with(header())) return;
  std::istringstream in(text->substr(header().size()));
  std::set<std::size_t> done;  // a point that is both best and start: its runs once
  std::string last_key;
  for (std::string line; std::getline(in, line);) {
    const auto comma = line.find(',');
    const auto second = comma == std::string::npos ? comma : line.find(',', comma + 1);
    std::size_t index = 0;
    const auto [end, error] = std::from_chars(line.data(), line.data() + std::min(comma, line.size()), index);
    if (second == std::string::npos || error != std::errc() || end != line.data() + comma) {
      held_.clear();  // not a file this class wrote: every run is computed again
      return;
    }
    const std::string key = line.substr(0, second);
    if (key != last_key && held_.contains(index)) done.insert(index);
    last_key = key;
    if (!done.contains(index)) held_[index].push_back(line.substr(second + 1));
  }
}

bool RobustnessRuns::holds(std::size_t index, const Evaluation& e) const {
  const auto it = held_.find(index);
  return (it == held_.end() ? 0 : it->second.size()) == runs_of(e);
}

void RobustnessRuns::set(const std::string& point, std::size_t index, const Objective& objective, const Evaluation& e) {
  if (!e.runs.empty()) {
    std::vector<std::string>& rows = held_[index];
    rows.clear();
    for (const RunRecord& r : e.runs) {
      std::string row = r.run;
      for (const std::string& c : {objective.spec().scenarios[r.scenario].name, std::to_string(r.seed),
                                   std::string(r.failure.empty() ? "1" : "0"), r.status, cell(r.distance_m),
                                   shortest(r.progress)}) {
        row += ',';
        row += c;
      }
      for (const std::optional<double>& m : r.metrics) {
        row += ',';
        row += cell(m);
      }
      row += ',';
      row += quoted(r.failure);
      rows.push_back(std::move(row));
    }
  }
  std::erase_if(points_, [&](const auto& p) { return p.first == point; });
  points_.emplace_back(point, index);
  std::string text = header();
  for (const auto& [name, at] : points_) {
    for (const std::string& row : held_[at]) text += std::to_string(at) + "," + name + "," + row + "\n";
  }
  write_atomic(file_, text);
}

}  // namespace wormtune
