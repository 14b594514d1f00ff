// The closed loop of the sine fit (sine_fit_loop.h).
#include "optim/fit/sine_fit_loop.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <optional>
#include <sstream>

#include "io/results.h"

namespace wormtune {
namespace {

using nlohmann::json;

// A metric of the table: its summary.json key (or a force range end), unit, scale, and the
// paper's Table 3 values of C and A in the pipe where the paper measured it.
struct Metric {
  const char* key;
  const char* label;
  const char* unit;
  double scale;
  const char* paper_pipe;  // "narrowing", "straight" or "" (not in the paper)
  const char* paper_C;
  const char* paper_A;
};
constexpr Metric kMetrics[] = {
    {"speed_mps", "speed after the ramp", "mm/s", 1e3, "straight", "160", "100"},
    {"speed_narrowing_mps", "speed, COM in the narrowing", "mm/s", 1e3, "narrowing", "110", "90"},
    {"slip_loss_J", "slip loss over the run", "J", 1, "narrowing", "9", "15"},
    {"cot_steady_J_per_kg_m", "steady COT", "J/(kg m)", 1, "straight", "0.1", "0.4"},
    {"cot_max_J_per_kg_m", "max COT over 1 s", "J/(kg m)", 1, "narrowing", "10", "> 30"},
    {"force_min_N", "lowest actuator force after the ramp", "N", 1, "narrowing", "-80", "-62.5"},
    {"force_max_N", "highest actuator force after the ramp", "N", 1, "narrowing", "50", "50"},
};

std::optional<double> metric(const LoopRun& run, const std::string& key) {
  if (key == "force_min_N") return run.force_min_N;
  if (key == "force_max_N") return run.force_max_N;
  return json_number(run.summary, key.c_str());
}

bool ok(const LoopRun& run) { return run.summary.value("status", "") == "ok"; }

}  // namespace

LoopRun loop_run(json summary, const ForceTrace& trace, double ramp_s) {
  LoopRun out{std::move(summary), 0, 0};
  bool any = false;
  for (std::size_t k = 0; k < trace.t.size(); ++k) {
    if (trace.t[k] < ramp_s) continue;
    for (const auto& F : trace.F) {
      out.force_min_N = any ? std::min(out.force_min_N, F[k]) : F[k];
      out.force_max_N = any ? std::max(out.force_max_N, F[k]) : F[k];
      any = true;
    }
  }
  return out;
}

std::vector<LoopPipe> loop_pipes(const PipeConfig& source) {
  if (source.preset == "paper_narrowing") return {{"narrowing", source}, {"straight", PipeConfig{}}};
  const bool straight = source.narrowings.empty() && source.table.empty();
  return {{straight ? "straight" : "source", source}};
}

json loop_comparison(const std::vector<LoopCell>& cells, const std::string& source_controller) {
  json out = {{"source_controller", source_controller}, {"pipes", json::object()}};
  for (const LoopCell& cell : cells) {
    json metrics = json::object();
    for (const Metric& m : kMetrics) {
      std::vector<double> v;
      for (const LoopRun& r : cell.runs)
        if (ok(r))
          if (auto x = metric(r, m.key)) v.push_back(*x * m.scale);
      double mean = 0, ss = 0;
      for (double x : v) mean += x / static_cast<double>(v.size());
      for (double x : v) ss += (x - mean) * (x - mean);
      json entry = {{"unit", m.unit}, {"n", v.size()}, {"values", v}};
      entry["mean"] = v.empty() ? json() : json(mean);
      entry["sd"] = v.size() > 1 ? json(std::sqrt(ss / static_cast<double>(v.size() - 1))) : json();
      metrics[m.key] = entry;
    }
    json failed = json::array();
    for (std::size_t k = 0; k < cell.runs.size(); ++k)
      if (!ok(cell.runs[k]))
        failed.push_back({{"seed", cell.seeds[k]}, {"status", cell.runs[k].summary.value("status", "")},
                          {"reason", cell.runs[k].summary.value("reason", "")}});
    out["pipes"][cell.pipe][cell.controller] = {{"seeds", cell.seeds}, {"metrics", metrics}, {"failed", failed}};
  }
  json paper = json::object();
  for (const Metric& m : kMetrics)
    paper[m.key] = {{"pipe", m.paper_pipe}, {"label", m.label}, {"unit", m.unit}, {"C", m.paper_C}, {"A", m.paper_A}};
  out["paper"] = paper;
  return out;
}

std::string loop_markdown(const json& comparison) {
  std::ostringstream md;
  const std::string source = comparison.at("source_controller");
  md << "# Closing the loop: " << source << " against the sine fitted to it\n\n"
     << "Each pipe's runs of the source controller (`" << source
     << "`, mean ± sd over its seeds) and of controller A with the fitted parameters "
        "(`fitted_sine.yaml`; deterministic, so its k-th run starts k x 0.1 um further along, "
        "one per seed, for the round-off spread of the stick/slip decisions), beside the paper's Table 3 values of C "
        "and of the A fitted to it, in the pipe where the paper measured each. The runs' "
        "directories are under `runs/`.\n\n"
     << "| pipe | quantity | unit | source | fitted sine | paper C | paper A |\n"
     << "| --- | --- | --- | --- | --- | --- | --- |\n";
  for (const auto& [pipe, controllers] : comparison.at("pipes").items()) {
    for (const Metric& m : kMetrics) {
      auto cell = [&](const char* controller) -> std::string {
        if (!controllers.contains(controller)) return "";
        const json& e = controllers.at(controller).at("metrics").at(m.key);
        if (e.at("mean").is_null()) return "n/a";
        const int digits = std::string(m.unit) == "J/(kg m)" ? 2 : 1;
        std::string text = fixed(e.at("mean").get<double>(), digits);
        if (!e.at("sd").is_null()) text += " ± " + fixed(e.at("sd").get<double>(), digits);
        return text + " (n=" + std::to_string(e.at("n").get<std::size_t>()) + ")";
      };
      const bool paper = pipe == m.paper_pipe;
      md << "| " << pipe << " | " << m.label << " | " << m.unit << " | " << cell("source") << " | "
         << cell("fitted_sine") << " | " << (paper ? m.paper_C : "") << " | " << (paper ? m.paper_A : "") << " |\n";
    }
  }
  md << "\nSpeeds are `speed_mps` and `speed_narrowing_mps` of summary.json, slip loss its "
        "`slip_loss_J` (the whole run, which ends when the head leaves the pipe), the COTs "
        "`cot_steady_J_per_kg_m` and `cot_max_J_per_kg_m`; the force range is over every "
        "segment's force after the ramp.\n";
  for (const auto& [pipe, controllers] : comparison.at("pipes").items())
    for (const auto& [controller, c] : controllers.items())
      for (const json& f : c.at("failed"))
        md << "\nFailed: " << controller << " in " << pipe << ", seed (or offset) " << f.at("seed") << ": "
           << f.at("status").get<std::string>() << ", " << f.at("reason").get<std::string>() << "\n";
  return md.str();
}

}  // namespace wormtune
