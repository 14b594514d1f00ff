#include "io/results.h"

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <iomanip>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string_view>
#include <system_error>
#include <vector>

#include "io/checksum.h"
#include "io/output_lock.h"
#include "wormtune/config_yaml.h"
#include "wormtune/gait_table.h"
#include "wormtune/playback_table.h"

namespace wormtune {
namespace fs = std::filesystem;

namespace {

// What the temporary files of `target` are named after: the name itself, or where that
// would not leave room in a file name (255 bytes) for the rest, its start and a checksum.
std::string temp_stem(const std::string& target) {
  constexpr std::size_t kRoom = 255 - 40;  // '.', ".tmp.", a pid and a counter
  if (target.size() <= kRoom) return target;
  return target.substr(0, kRoom - 17) + "~" + checksum(target);
}

// A name in the target's own directory (rename is atomic only within a file system),
// hidden, and unique across the processes and threads that may write there at once.
fs::path temp_path(const fs::path& path) {
  static std::atomic<unsigned> counter{0};
  const std::string name = temp_stem(path.filename().string()) + ".tmp." + std::to_string(::getpid()) + "." +
                           std::to_string(counter++);
  return path.parent_path() / ('.' + name);
}

// The process id in a temporary name of temp_path(), if `name` is one for `target`.
std::optional<pid_t> writer_of(const std::string& name, const std::string& target) {
  const std::string prefix = '.' + temp_stem(target) + ".tmp.";
  if (!name.starts_with(prefix)) return std::nullopt;
  pid_t pid = 0;
  const char* first = name.data() + prefix.size();
  const auto [end, ec] = std::from_chars(first, name.data() + name.size(), pid);
  if (ec != std::errc{} || end == first || *end != '.' || pid <= 0) return std::nullopt;
  return pid;
}

// Removes the temporary files of `path` that writers killed before they could rename them
// left beside it: those of processes that no longer exist (on this machine: a writer on
// another host sharing the directory would look dead). A live writer's stay.
void remove_stale_temporaries(const fs::path& path) {
  std::error_code error;
  const std::string target = path.filename().string();
  for (const auto& entry : fs::directory_iterator(path.parent_path().empty() ? "." : path.parent_path(), error)) {
    const auto pid = writer_of(entry.path().filename().string(), target);
    if (pid && ::kill(*pid, 0) != 0 && errno == ESRCH) fs::remove(entry.path(), error);
  }
}

// Creates `file` (which must not exist), writes `contents` and syncs it to disk.
void write_synced(const fs::path& file, const std::string& contents) {
  const int fd = ::open(file.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
  if (fd < 0) {
    throw std::system_error(errno, std::generic_category(), "cannot create " + file.string());
  }
  int error = 0;
  for (std::string_view rest = contents; !rest.empty() && error == 0;) {
    const ssize_t written = ::write(fd, rest.data(), rest.size());
    if (written >= 0) {
      rest.remove_prefix(static_cast<std::size_t>(written));
    } else if (errno != EINTR) {
      error = errno;
    }
  }
  if (error == 0 && ::fsync(fd) != 0) error = errno;
  if (::close(fd) != 0 && error == 0) error = errno;
  if (error != 0) {
    throw std::system_error(error, std::generic_category(), "cannot write " + file.string());
  }
}

// Builds CSV text field by field.
class Csv {
 public:
  // `reserve`: the text's size, or more (one allocation instead of the doublings).
  explicit Csv(std::size_t reserve = 0) { out_.reserve(reserve); }
  Csv& operator<<(std::string_view text) {
    separate();
    out_ += text;
    return *this;
  }
  // Shortest form that parses back to the same double.
  Csv& operator<<(double v) {
    char buf[32];
    const auto end = std::to_chars(buf, buf + sizeof buf, v).ptr;
    return *this << std::string_view(buf, static_cast<std::size_t>(end - buf));
  }
  Csv& operator<<(int v) { return *this << std::string_view(std::to_string(v)); }
  // Columns prefix{first}suffix .. prefix{last}suffix.
  Csv& columns(std::string_view prefix, int first, int last, std::string_view suffix) {
    for (int i = first; i <= last; ++i) {
      *this << std::string(prefix) + std::to_string(i) + std::string(suffix);
    }
    return *this;
  }
  template <class T>
  Csv& values(const std::vector<T>& v) {
    for (const T& x : v) *this << x;
    return *this;
  }
  void end_row() {
    out_ += '\n';
    row_start_ = true;
  }
  std::string take() { return std::move(out_); }  // a copy would double the memory

 private:
  void separate() {
    if (!row_start_) out_ += ',';
    row_start_ = false;
  }
  std::string out_;
  bool row_start_ = true;
};

std::vector<int> state_codes(const std::vector<ContactState>& states) {
  std::vector<int> codes;
  codes.reserve(states.size());
  for (ContactState s : states) codes.push_back(static_cast<int>(s));
  return codes;
}

void check_sample(const Sample& s, std::size_t n) {
  if (s.x.size() != n + 1 || s.length.size() != n || s.state.size() != n ||
      s.normal.size() != n || s.tangential.size() != n || s.force.size() != n) {
    throw std::invalid_argument("series_csv: a sample does not have " + std::to_string(n) +
                                " segments");
  }
}

template <class T>
nlohmann::json nullable(const std::optional<T>& v) {
  if (v) return *v;
  return nullptr;
}

}  // namespace

void prepare_output_dir(const fs::path& dir) {
  const std::string named = "the output directory '" + dir.string() + "'";
  check_output_dir_kept(dir);
  std::error_code error;
  fs::create_directories(dir, error);
  if (error) throw std::system_error(error, "cannot create " + named);
  // A file written and removed: permissions, read-only mounts, ACLs and quotas all show.
  remove_stale_temporaries(dir / "probe");
  const fs::path probe = temp_path(dir / "probe");
  try {
    write_synced(probe, "");
  } catch (const std::system_error& e) {
    fs::remove(probe, error);
    throw std::system_error(e.code(), "cannot write to " + named);
  }
  fs::remove(probe, error);
  if (error) throw std::system_error(error, "cannot remove a file from " + named);
}

void remove_earlier_results(const fs::path& dir, std::initializer_list<const char*> names) {
  for (const char* name : names) {
    std::error_code error;
    fs::remove(dir / name, error);
    if (error) throw std::system_error(error, "cannot remove the earlier " + (dir / name).string());
  }
}

const char* version() { return WORMTUNE_VERSION; }

void write_atomic(const fs::path& path, const std::string& contents) {
  check_output_dir_kept(path);
  if (path.has_parent_path()) fs::create_directories(path.parent_path());
  remove_stale_temporaries(path);
  const fs::path temp = temp_path(path);
  try {
    write_synced(temp, contents);
    fs::rename(temp, path);
  } catch (...) {
    std::error_code ignored;
    fs::remove(temp, ignored);
    check_output_dir_kept(path);  // a deletion while it wrote is said as one
    throw;
  }
}

nlohmann::json to_json(const Summary& s) {
  return {
      {"wormtune_version", version()},  // which code made the result
      {"controller", s.controller},
      {"segments", s.segments},
      {"sim_time_s", s.sim_time_s},
      {"distance_m", nullable(s.distance_m)},
      {"speed_mps", nullable(s.speed_mps)},
      {"speed_straight_mps", nullable(s.speed_straight_mps)},
      {"speed_narrowing_mps", nullable(s.speed_narrowing_mps)},
      {"slip_loss_J", nullable(s.slip_loss_J)},
      {"impact_loss_J", nullable(s.impact_loss_J)},
      {"numerical_dissipation_J", nullable(s.numerical_dissipation_J)},
      {"actuator_work_J", nullable(s.actuator_work_J)},
      {"actuator_positive_work_J", nullable(s.actuator_positive_work_J)},
      {"stored_energy_change_J", nullable(s.stored_energy_change_J)},
      {"energy_residual_J", nullable(s.energy_residual_J)},
      {"energy_tolerance_J", nullable(s.energy_tolerance_J)},
      {"damper_loss_J", nullable(s.damper_loss_J)},
      {"cot_steady_J_per_kg_m", nullable(s.cot_steady_J_per_kg_m)},
      {"cot_max_J_per_kg_m", nullable(s.cot_max_J_per_kg_m)},
      {"cot_worst_case_estimate", nullable(s.cot_worst_case_estimate)},
      {"cot_nonanchoring_estimate", nullable(s.cot_nonanchoring_estimate)},
      {"mean_normal_force_N", nullable(s.mean_normal_force_N)},
      {"max_normal_force_N", nullable(s.max_normal_force_N)},
      {"max_impact_impulse_Ns", nullable(s.max_impact_impulse_Ns)},
      {"passed_narrowing", nullable(s.passed_narrowing)},
      {"narrowings_m", s.narrowings_m},
      {"status", s.status},
      {"reason", s.reason},
      {"steps", s.steps},
      {"halvings", s.halvings},
      {"event_refinements", s.event_refinements},
      {"newton_iterations_mean", nullable(s.newton_iterations_mean)},
      {"newton_iterations_max", s.newton_iterations_max},
      {"active_set_passes_mean", nullable(s.active_set_passes_mean)},
      {"active_set_max", s.active_set_max},
      {"worst_complementarity", nullable(s.worst_complementarity)},
      {"min_dt_s", nullable(s.min_dt_s)},
  };
}

std::string series_csv(const Run& run) {
  const int n = run.ticks.segments;
  Csv csv(run.series_text_bytes());
  csv << "t_s" << "com_m" << "kinetic_J" << "spring_J" << "torsion_J" << "actuator_work_J"
      << "external_work_J" << "slip_loss_J" << "impact_loss_J" << "damper_loss_J"
      << "numerical_dissipation_J";
  csv.columns("x", 0, n, "_m").columns("l", 1, n, "_m").columns("state", 1, n, "");
  csv.columns("N", 1, n, "_N").columns("T", 1, n, "_N").columns("F", 1, n, "_N");
  csv.end_row();
  for (const Sample& s : run.series) {
    check_sample(s, static_cast<std::size_t>(n));
    const EnergyLedger& e = s.ledger;
    csv << s.t << s.com << s.kinetic_J << s.spring_J << s.torsion_J << e.actuator_work_J
        << e.external_work_J << e.slip_loss_J << e.impact_loss_J << e.damper_loss_J
        << e.numerical_dissipation_J;
    csv.values(s.x).values(s.length).values(state_codes(s.state));
    csv.values(s.normal).values(s.tangential).values(s.force);
    csv.end_row();
  }
  return csv.take();
}

std::string playback_forces_csv(const PlaybackConfig& p) {
  Csv csv;
  for (const std::string& column : playback_force_columns(p.forces.empty() ? 0 : static_cast<int>(p.forces.front().size())))
    csv << column;
  csv.end_row();
  const double rows = static_cast<double>(p.forces.size());
  for (std::size_t r = 0; r < p.forces.size(); ++r) {
    csv << r * p.period_s / rows;
    csv.values(p.forces[r]).end_row();
  }
  return csv.take();
}

std::string playback_start_csv(const PlaybackConfig& p) {
  if (p.start.empty()) return "";
  Csv csv;
  for (const std::string& column : playback_start_columns((static_cast<int>(p.start.size()) - 2) / 6)) csv << column;
  csv.end_row();
  csv.values(p.start).end_row();
  return csv.take();
}

std::string gait_csv(const GaitReference& g) {
  Csv csv;
  const int n = g.length_m.empty() ? 0 : static_cast<int>(g.length_m.front().size());
  for (const std::string& column : gait_columns(n)) csv << column;
  csv.end_row();
  for (std::size_t r = 0; r < g.t_s.size(); ++r) {
    csv << g.t_s[r];
    csv.values(g.length_m[r]).values(g.x_m[r]).values(g.force_N[r]).values(g.normal_N[r]).values(g.tangential_N[r]);
    for (const char c : g.contact[r]) csv << static_cast<int>(c);
    csv.end_row();
  }
  return csv.take();
}

std::string controller_trace_csv(const Run& run) {
  const auto& trace = run.controller_trace;
  const std::size_t width = trace.empty() ? 0 : trace.front().size();
  if (!trace.empty() && trace.size() != run.ticks.t.size()) {
    throw std::invalid_argument("controller_trace_csv: not one trace row per control tick");
  }
  if (!trace.empty() && run.controller_trace_names.size() != width) {
    throw std::invalid_argument("controller_trace_csv: not one name per trace value");
  }
  Csv csv(run.trace_text_bytes());
  csv << "t_s";
  for (const std::string& name : run.controller_trace_names) csv << name;
  csv.end_row();
  for (std::size_t k = 0; k < trace.size(); ++k) {
    if (trace[k].size() != width) {
      throw std::invalid_argument("controller_trace_csv: trace rows differ in length");
    }
    csv << run.ticks.t[k];
    csv.values(trace[k]);
    csv.end_row();
  }
  return csv.take();
}

Config naming_copies(const Config& config, const fs::path& dir) {
  Config named = config;
  PlaybackConfig& playback = named.controller.playback;
  if (named.controller.type == "playback") {
    playback.file = (dir / "playback_forces.csv").string();
    if (!playback.start.empty()) playback.start_file = (dir / "playback_start.csv").string();
  }
  if (named.controller.type == "gait_follower") named.controller.gait_follower.file = (dir / "gait.csv").string();
  return named;
}

Config naming_copies_of(const Config& config, const Config& base, const fs::path& dir) {
  const ControllerConfig& c = config.controller;
  const ControllerConfig& b = base.controller;
  const bool same = c.type == b.type && c.playback.file == b.playback.file &&
                    c.playback.start_file == b.playback.start_file && c.gait_follower.file == b.gait_follower.file;
  return same ? naming_copies(config, dir) : config;
}

Config resolved_in(const fs::path& dir, const Config& config) {
  Config resolved = naming_copies(config, "");
  resolved.output.dir = dir.string();
  return resolved;
}

ResultFiles companion_files(const Config& config) {
  using Contents = std::optional<std::string>;
  const PlaybackConfig& playback = config.controller.playback;
  const bool playing = config.controller.type == "playback";
  const bool following = config.controller.type == "gait_follower";
  ResultFiles files;
  files.emplace_back("playback_forces.csv", playing ? Contents(playback_forces_csv(playback)) : std::nullopt);
  files.emplace_back("playback_start.csv",
                     playing && !playback.start.empty() ? Contents(playback_start_csv(playback)) : std::nullopt);
  files.emplace_back("gait.csv", following ? Contents(gait_csv(config.controller.gait_follower.gait)) : std::nullopt);
  return files;
}

ResultFiles result_files(const fs::path& dir, const Config& config, const Run& run, const Summary& summary) {
  const Config resolved = resolved_in(dir, config);
  using Contents = std::optional<std::string>;
  ResultFiles files;
  // Each data file is listed in the summary by its size and checksum, so that a resume
  // reuses the run only while its files are the ones written (check_result_files).
  nlohmann::json listed = nlohmann::json::object();
  const auto add = [&](const char* name, Contents text, bool list) {
    if (text && list) listed[name] = {{"bytes", text->size()}, {"checksum", checksum(*text)}};
    files.emplace_back(name, std::move(text));
  };
  // A playback's table and start state, and controller D's gait, go beside the config, which
  // names them there: the directory reruns wherever it is moved.
  for (auto& [name, text] : companion_files(resolved)) add(name.c_str(), std::move(text), true);
  // The config is not listed: a moved directory's is rewritten, and a resume compares it
  // key by key anyway.
  add("config.resolved.yaml", to_yaml(resolved), false);
  add("series.csv", series_csv(run), true);
  add("controller_trace.csv", run.controller_trace.empty() ? std::nullopt : Contents(controller_trace_csv(run)), true);
  // The wall time differs between runs of the same config: beside the results, not in them.
  add("timing.json", nlohmann::json{{"wall_time_s", summary.wall_time_s}}.dump(2) + "\n", false);
  nlohmann::json json = to_json(summary);
  json["files"] = std::move(listed);
  // Invalid UTF-8 in a failure reason must not cost the summary.
  files.emplace_back("summary.json", json.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n");
  return files;
}

void write_present(const fs::path& dir, const ResultFiles& files) {
  for (const auto& [name, contents] : files) {
    if (contents) write_atomic(dir / name, *contents);
  }
}

void write_result_files(const fs::path& dir, const ResultFiles& files) {
  // summary.json goes last: where it exists, the other files are complete and of this run.
  fs::remove(dir / "summary.json");
  for (const auto& [name, contents] : files) {
    if (contents) {
      write_atomic(dir / name, *contents);
    } else {
      fs::remove(dir / name);  // a stale one from an earlier run
      remove_stale_temporaries(dir / name);
    }
  }
}

nlohmann::json write_results(const fs::path& dir, const Config& config, const Run& run, const Summary& summary) {
  const ResultFiles files = result_files(dir, config, run, summary);
  write_result_files(dir, files);
  return nlohmann::json::parse(*files.back().second);
}

std::optional<std::string> check_result_files(const fs::path& dir, const nlohmann::json& summary) {
  const nlohmann::json files = summary.value("files", nlohmann::json());
  if (!files.is_object()) return "its summary.json lists no files";
  for (const auto& [name, written] : files.items()) {
    std::error_code error;
    const auto bytes = fs::file_size(dir / name, error);
    if (error) return name + (fs::exists(dir / name, error) ? " is not a regular file" : " is missing");
    const nlohmann::json said = written.is_object() ? written.value("bytes", nlohmann::json()) : nlohmann::json();
    if (!said.is_number_unsigned() || said.get<std::uintmax_t>() != bytes) {
      return name + " is " + std::to_string(bytes) + " bytes, its summary.json says " + said.dump();
    }
    if (file_checksum(dir / name) != written.value("checksum", std::string())) {
      return name + " does not match the checksum in its summary.json (edited since it was written)";
    }
  }
  return std::nullopt;
}

std::optional<double> json_number(const nlohmann::json& j, const char* key) {
  const nlohmann::json& v = j.value(key, nlohmann::json());
  return v.is_number() ? std::optional<double>(v.get<double>()) : std::nullopt;
}

std::optional<double> per_metre(std::optional<double> value, std::optional<double> distance_m) {
  if (!value || !distance_m || !(*distance_m > 0)) return std::nullopt;
  const double rate = *value / *distance_m;
  if (!std::isfinite(rate)) return std::nullopt;  // a distance too small to divide by
  return rate;
}

std::string fixed(double v, int digits) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(digits) << v;
  return s.str();
}

}  // namespace wormtune
