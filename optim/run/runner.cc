#include "optim/run/runner.h"

#include <algorithm>
#include <atomic>
#include <exception>
#include <filesystem>
#include <mutex>
#include <new>
#include <stdexcept>
#include <optional>
#include <thread>

#include "io/results.h"
#include "optim/run/interrupt.h"
#include "optim/run/yaml_reader.h"
#include "wormtune/config_yaml.h"
#include "wormtune/metrics.h"
#include "wormtune/model.h"
#include "wormtune/simulate.h"

namespace wormtune {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// Whether the resolved config an earlier run wrote into `dir` is `config`, wherever its
// output went (the same directory may be named another way, or have been moved). A
// playback's table and start state, and controller D's gait, count by what they hold: the
// earlier run's are the copies beside its config, which names them relative to `dir`.
bool same_run(const fs::path& dir, const std::string& resolved, const Config& config) {
  Config earlier;
  try {
    earlier = parse_config(resolved, (dir / "config.resolved.yaml").string());
  } catch (const std::exception&) {
    return false;  // not a config of this version: run again
  }
  earlier.output.dir = config.output.dir;
  PlaybackConfig& played = earlier.controller.playback;
  const PlaybackConfig& playing = config.controller.playback;
  if (played.forces != playing.forces || played.start != playing.start) return false;
  played.file = playing.file;
  played.start_file = playing.start_file;
  GaitFollowerConfig& followed = earlier.controller.gait_follower;
  if (followed.gait != config.controller.gait_follower.gait) return false;
  followed.file = config.controller.gait_follower.file;
  return to_yaml(earlier) == to_yaml(config);
}

// What an earlier run in the directory leaves to reuse: its summary, or why not.
struct Earlier {
  std::optional<json> summary;  // an earlier run of exactly this config by this version
  std::string redo;             // else, if it was one but its files changed since: what changed
};

// The summary of an earlier run of exactly this config by this version, if its directory
// holds one and its files are those its summary.json lists (sizes and checksums: a
// truncated or edited series.csv is run again, not believed). write_results writes
// summary.json last, so with it the other files were complete; the time series must be
// there too (the published reference results leave it out), since the plots and the fits
// read it. Where the directory has moved since, its resolved config is rewritten to name
// where it is now.
Earlier earlier_run(const Config& config) {
  const fs::path dir = config.output.dir;
  const auto resolved = read_text(dir / "config.resolved.yaml");
  if (!resolved || !same_run(dir, *resolved, config)) return {};
  const auto text = read_text(dir / "summary.json");
  if (!text) return {};
  json summary = json::parse(*text, nullptr, false);
  if (summary.is_discarded() || summary.value("wormtune_version", "") != version()) return {};
  if (auto changed = check_result_files(dir, summary)) return {std::nullopt, *changed};
  if (const std::string now = to_yaml(resolved_in(dir, config)); *resolved != now) {
    write_atomic(dir / "config.resolved.yaml", now);
  }
  return {std::move(summary), {}};
}

json error_summary(const Config& config, const std::string& reason) {
  Summary summary;
  summary.controller = config.controller.type;
  summary.segments = config.body.segments;
  summary.status = "error";
  summary.reason = reason;
  return to_json(summary);
}

// A run that threw leaves only its summary.json, without a config to resume from.
json record_error(const Config& config, const std::string& reason) {
  const fs::path dir = config.output.dir;
  for (const char* stale : {"config.resolved.yaml", "series.csv", "controller_trace.csv", "timing.json"}) {
    fs::remove(dir / stale);
  }
  const json j = error_summary(config, reason);
  write_atomic(dir / "summary.json", dump(j));
  return j;
}

// What a computed run leaves: written files, writing them, and its outcome.
RunOutcome finish(const RunSpec& spec, ComputedRun computed, bool write_files, std::string redone) {
  if (write_files) {
    if (computed.error) {
      return {.summary = record_error(spec.config, *computed.error), .skipped = false, .redone = std::move(redone),
              .wall_time_s = 0, .run = nullptr};
    }
    write_result_files(spec.config.output.dir, computed.files);
    computed.summary = json::parse(*computed.files.back().second);  // summary.json, with its "files"
  }
  return {.summary = std::move(computed.summary), .skipped = false, .redone = std::move(redone),
          .wall_time_s = computed.wall_time_s, .run = std::move(computed.run)};
}

RunPool* g_pool = nullptr;

}  // namespace

ComputedRun compute_run(const RunSpec& spec, bool write_files,
                        const std::function<Run(const Config&, const SimulateOptions&)>& simulate_hook) {
  const Config& config = spec.config;
  // A running simulation is abandoned once a signal asks to stop, writing nothing: a
  // resume runs it again.
  const SimulateOptions simulate_options{.progress = [](double) { stop_if_interrupted(); },
                                         .record_series = write_files || spec.keep_run};
  Run run;
  Summary summary;
  try {
    run = simulate_hook ? simulate_hook(config, simulate_options) : simulate(config, simulate_options);
    summary = summarize(Model(config), config, run);
  } catch (const Interrupted&) {
    throw;
  } catch (const std::bad_alloc&) {
    if (write_files) return {error_summary(config, "out of memory"), "out of memory", {}, 0};
    // The machine's limit, not a fact about the run (it depends on the runs sharing it): an
    // objective must not score it as a failed point. The job stops; run again, resumed, it recomputes.
    throw std::runtime_error(run_label(spec) + ": out of memory (a property of this machine and of the runs sharing it, "
                             "not of the point); run again, with fewer threads (--jobs) or ranks per node, to resume");
  } catch (const std::exception& e) {
    return {error_summary(config, e.what()), e.what(), {}, 0};
  }
  ComputedRun computed{to_json(summary), std::nullopt, {}, summary.wall_time_s};
  if (write_files) computed.files = result_files(config.output.dir, config, run, summary);
  if (spec.keep_run) computed.run = std::make_shared<const Run>(std::move(run));
  return computed;
}

void set_run_pool(RunPool* pool) { g_pool = pool; }

void set_run_time_limit(double seconds) {
  if (g_pool != nullptr) g_pool->set_run_time_limit(seconds);
}

std::size_t run_slots(int jobs) {
  return static_cast<std::size_t>(std::max(jobs, 1)) * static_cast<std::size_t>(g_pool ? g_pool->processes() : 1);
}

std::string run_label(const RunSpec& run) {
  return "'" + run.title + "'" + (run.context.empty() ? "" : " (at " + run.context + ")");
}

bool RunOutcome::ok() const { return summary.value("status", "") == "ok"; }

std::string dump(const json& j) {
  // Invalid UTF-8 in a failure reason must not cost the file.
  return j.dump(2, ' ', false, json::error_handler_t::replace) + "\n";
}

void parallel_for(std::size_t count, int jobs, const std::function<void(std::size_t)>& work) {
  std::atomic<std::size_t> next{0};
  const auto worker = [&] {
    for (std::size_t i = next++; i < count; i = next++) work(i);
  };
  std::vector<std::jthread> helpers;
  const auto threads = std::min<std::size_t>(static_cast<std::size_t>(std::max(jobs, 1)), count);
  for (std::size_t t = 1; t < threads; ++t) helpers.emplace_back(worker);
  worker();
}  // the jthreads join here

std::vector<RunOutcome> run_all(const std::vector<RunSpec>& runs, const RunnerOptions& options) {
  std::vector<RunOutcome> outcomes(runs.size());
  std::vector<std::exception_ptr> errors(runs.size());
  std::mutex progress_mutex;
  std::size_t done = 0;
  // Records run i's outcome, or what it threw (rethrown below, once every run is done).
  const auto record = [&](std::size_t i, const std::function<RunOutcome()>& outcome) {
    try {
      outcomes[i] = outcome();
      const std::lock_guard lock(progress_mutex);
      ++done;
      if (options.progress) options.progress(i, outcomes[i], done, runs.size());
    } catch (...) {
      errors[i] = std::current_exception();
    }
  };
  // A file-writing run that stands from before is not rerun; the others find out whether
  // their directory can be written before they simulate.
  const auto earlier = [&](std::size_t i) {
    stop_if_interrupted();  // no new run once a signal asked to stop
    Earlier found;
    if (options.write_files) {
      found = earlier_run(runs[i].config);
      if (!found.summary) prepare_output_dir(runs[i].config.output.dir);
    }
    return found;
  };
  if (g_pool == nullptr || options.simulate) {
    parallel_for(runs.size(), options.jobs, [&](std::size_t i) {
      record(i, [&] {
        Earlier found = earlier(i);
        if (found.summary) return RunOutcome{.summary = std::move(*found.summary), .skipped = true, .redone = {}, .wall_time_s = 0};
        return finish(runs[i], compute_run(runs[i], options.write_files, options.simulate), options.write_files,
                      std::move(found.redo));
      });
    });
  } else {
    std::vector<std::size_t> todo;
    std::vector<std::string> redo(runs.size());
    for (std::size_t i = 0; i < runs.size(); ++i) {
      try {
        Earlier found = earlier(i);
        if (found.summary) {
          record(i, [&] { return RunOutcome{.summary = std::move(*found.summary), .skipped = true, .redone = {}, .wall_time_s = 0}; });
        } else {
          redo[i] = std::move(found.redo);
          todo.push_back(i);
        }
      } catch (...) {
        errors[i] = std::current_exception();
      }
    }
    stop_if_interrupted();  // a signal while the earlier runs were checked: hand out none
    g_pool->compute(runs, todo, options.jobs, options.write_files, [&](std::size_t i, ComputedRun computed) {
      record(i, [&] { return finish(runs[i], std::move(computed), options.write_files, std::move(redo[i])); });
    });
  }
  for (const auto& error : errors) {
    if (error) std::rethrow_exception(error);
  }
  return outcomes;
}

}  // namespace wormtune
