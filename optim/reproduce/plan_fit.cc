#include "optim/reproduce/plan_fit.h"

#include "io/results.h"
#include "wormtune/config_yaml.h"

namespace wormtune {
namespace {

using nlohmann::json;

constexpr double kPaperBOverA = 0.10, kPaperCOverA = 0.70;  // section 5.1

// An estimate of the pooled fit with its standard error and the seeds' own fits' spread.
json estimate(const json& file, const char* key) {
  if (file["fit"][key].is_null()) return nullptr;  // c without an active clip
  return {{"value", file["fit"][key]["value"]},
          {"se", file["fit"][key]["se"]},
          {"over_seeds", file["spread_over_seeds"][key]}};
}

json ratio(const json& file, const char* key, double paper) {
  return {{"value", file["fit"][key]}, {"over_seeds", file["spread_over_seeds"][key]}, {"paper", paper}};
}

json summary_of(const Plan& plan, const EntryFit& fit, const std::vector<std::uint64_t>& seeds) {
  const PlanEntry& entry = plan.entries[fit.entry];
  json s = {{"entry", entry.name},
            {"source", entry.fit->entry},
            {"segment", entry.fit->segment},
            {"pipe", entry.fit->pipe},
            {"seeds", seeds},
            {"file", fit_file_name(entry)},
            {"status", fit.report ? "ok" : "fit_failed"},
            {"reason", fit.failure}};
  if (!fit.report) return s;
  const json& f = fit.file;
  s.update({{"window_s", f["window_s"]},
            {"samples", f["fit"]["samples"]},
            {"A_N", estimate(f, "A_N")},
            {"b_N", estimate(f, "b_N")},
            {"c_N", estimate(f, "c_N")},
            {"f_Hz", estimate(f, "f_Hz")},
            {"b_over_A", ratio(f, "b_over_A", kPaperBOverA)},
            {"c_over_A", ratio(f, "c_over_A", kPaperCOverA)},
            {"clip_active", f["fit"]["clip_active"]},
            {"r2", f["fit"]["r2"]},
            {"rmse_N", f["fit"]["rmse_N"]},
            {"waves", f["waves"]},
            {"fitted_sine", f["fitted_sine"]}});
  return s;
}

}  // namespace

std::string fit_file_name(const PlanEntry& entry) { return "fit_" + entry.name + ".json"; }

EntryFit fit_entry(const Plan& plan, std::size_t e, const std::vector<PlannedRun>& runs,
                   const std::vector<RunOutcome>& outcomes) {
  const PlanEntry& entry = plan.entries[e];
  const PlanFit& spec = *entry.fit;
  EntryFit fit{.entry = e, .report = std::nullopt, .failure = "", .file = {}, .summary = {}};
  std::vector<ForceTrace> traces;
  std::vector<std::uint64_t> seeds;
  for (std::size_t r = 0; r < runs.size(); ++r) {
    const PlanEntry& source = plan.entries[runs[r].entry];
    if (source.name != spec.entry || runs[r].pipe != spec.pipe || !outcomes[r].ok()) continue;
    seeds.push_back(runs[r].config.seed);
    try {
      traces.push_back(read_run_directory(runs[r].config.output.dir).trace);
    } catch (const FitInputError& error) {
      fit.failure = error.what();
    }
  }
  if (traces.empty() && fit.failure.empty()) {
    fit.failure = "no run of " + spec.entry + " in " + spec.pipe + " finished";
  }
  if (fit.failure.empty()) {
    try {
      FitSineRequest request;
      request.segment = spec.segment;
      fit.report = fit_sine_report(traces, seeds, entry.controller.sine, request);
    } catch (const FitInputError& error) {
      fit.failure = error.what();
    } catch (const FitFailure& error) {
      fit.failure = error.what();
    }
  }
  if (fit.report) {
    // A fit of odd data may give a sine eq. 6 does not allow (say a negative clip).
    Config fitted = plan.base;
    fitted.controller = entry.controller;
    fitted.controller.sine = fit.report->fitted;
    try {
      validate(fitted, "the sine fitted for " + entry.name);
    } catch (const ConfigError& error) {
      fit.failure = error.what();
      fit.report.reset();
    }
  }
  if (fit.report) {
    fit.file = to_json(*fit.report);
  } else {
    fit.file = {{"status", "fit_failed"}, {"reason", fit.failure}};
  }
  fit.file["source"] = {{"entry", spec.entry}, {"segment", spec.segment}, {"pipe", spec.pipe},
                        {"seeds", seeds}, {"read_from", "each run's series.csv (F{i}_N at output.every_s)"},
                        {"wormtune_version", version()}};
  fit.summary = summary_of(plan, fit, seeds);
  return fit;
}

}  // namespace wormtune
