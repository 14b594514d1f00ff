#include "optim/run/run_record.h"

#include <cstdint>
#include <cstring>
#include <map>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace wormtune {
namespace {

using nlohmann::json;

// Each struct's fields in one list, which both directions read: a field cannot be written
// and then forgotten on the way back.
const auto ledger_fields = [](auto& e, auto&& field) {
  field("actuator_work", e.actuator_work_J);
  field("external_work", e.external_work_J);
  field("spring_change", e.spring_change_J);
  field("torsion_change", e.torsion_change_J);
  field("kinetic_change", e.kinetic_change_J);
  field("slip_loss", e.slip_loss_J);
  field("impact_loss", e.impact_loss_J);
  field("damper_loss", e.damper_loss_J);
  field("numerical_dissipation", e.numerical_dissipation_J);
  field("actuator_positive_work", e.actuator_positive_work_J);
};
const auto stats_fields = [](auto& s, auto&& field) {
  field("steps", s.steps);
  field("halvings", s.halvings);
  field("event_refinements", s.event_refinements);
  field("newton_iterations", s.newton_iterations);
  field("newton_max", s.newton_max);
  field("active_set_passes", s.active_set_passes);
  field("active_set_max", s.active_set_max);
  field("worst_complementarity", s.worst_complementarity);
  field("min_dt", s.min_dt_s);
};
const auto tick_fields = [](auto& t, auto&& field) {
  field("segments", t.segments);
  field("t", t.t);
  field("com", t.com);
  field("slip_loss", t.slip_loss);
  field("actuator_work", t.actuator_work);
  field("mean_normal", t.mean_normal);
  field("force", t.force);
  field("impulse_max", t.impulse_max);
};
// A sample's numbers; its contact states go apart (one byte each).
const auto sample_fields = [](auto& s, auto&& field) {
  field("t", s.t);
  field("com", s.com);
  field("kinetic", s.kinetic_J);
  field("spring", s.spring_J);
  field("torsion", s.torsion_J);
  field("x", s.x);
  field("length", s.length);
  field("normal", s.normal);
  field("tangential", s.tangential);
  field("force", s.force);
  ledger_fields(s.ledger, [&field](const char* key, auto& v) { field((std::string("ledger.") + key).c_str(), v); });
};

// Arrays of numbers travel as their bytes (CBOR byte strings): a JSON array of a replay's
// million numbers took longer to build and read than the run took to simulate. The ranks
// of one job share the machine's byte order and double format.
template <class T>
json bytes_of(const std::vector<T>& values) {
  std::vector<std::uint8_t> bytes(values.size() * sizeof(T));
  if (!bytes.empty()) std::memcpy(bytes.data(), values.data(), bytes.size());
  return json::binary(std::move(bytes));
}
template <class T>
std::vector<T> values_of(const json& j) {
  const std::vector<std::uint8_t>& bytes = j.get_binary();
  if (bytes.size() % sizeof(T) != 0) throw std::runtime_error("a run's record: an array of another type");
  std::vector<T> values(bytes.size() / sizeof(T));
  if (!bytes.empty()) std::memcpy(values.data(), bytes.data(), bytes.size());
  return values;
}

template <class T, class Fields>
json put(const T& value, const Fields& fields) {
  json j = json::object();
  fields(value, [&j](const char* key, const auto& v) {
    if constexpr (std::is_same_v<std::decay_t<decltype(v)>, std::vector<double>>) {
      j[key] = bytes_of(v);
    } else {
      j[key] = v;
    }
  });
  return j;
}
template <class T, class Fields>
void get(const json& j, T& value, const Fields& fields) {
  fields(value, [&j](const char* key, auto& v) {
    if constexpr (std::is_same_v<std::decay_t<decltype(v)>, std::vector<double>>) {
      v = values_of<double>(j.at(key));
    } else {
      j.at(key).get_to(v);
    }
  });
}

// Rows of numbers (the series' samples, the controller trace) as columns: a field's values
// of every row one after another, each row as wide as the first.
struct Columns {
  std::map<std::string, std::vector<double>> values;
  std::map<std::string, std::size_t> width;
  void add(const std::string& key, const double* v, std::size_t n) {
    const auto [w, first] = width.try_emplace(key, n);
    if (!first && w->second != n) throw std::logic_error("a run's record: rows of " + key + " of different widths");
    values[key].insert(values[key].end(), v, v + n);
  }
  json to_json(std::size_t rows) const {
    json j = {{"rows", rows}};
    for (const auto& [key, v] : values) j[key] = {{"width", width.at(key)}, {"values", bytes_of(v)}};
    return j;
  }
};
// Row r of a column written by Columns: its width numbers into `out`.
struct ColumnReader {
  std::map<std::string, std::vector<double>> values;
  std::map<std::string, std::size_t> width;
  explicit ColumnReader(const json& j) {
    for (const auto& [key, column] : j.items()) {
      if (key == "rows") continue;
      width[key] = column.at("width").get<std::size_t>();
      values[key] = values_of<double>(column.at("values"));
      if (values[key].size() != width[key] * j.at("rows").get<std::size_t>()) {
        throw std::runtime_error("a run's record: column " + key + " of another length");
      }
    }
  }
  const double* row(const std::string& key, std::size_t r) const { return values.at(key).data() + r * width.at(key); }
};

}  // namespace

json run_to_json(const Run& run) {
  Columns series;
  std::vector<std::int8_t> states;
  for (const Sample& s : run.series) {
    sample_fields(s, [&series](const std::string& key, const auto& v) {
      if constexpr (std::is_same_v<std::decay_t<decltype(v)>, double>) {
        series.add(key, &v, 1);
      } else {
        series.add(key, v.data(), v.size());
      }
    });
    for (const ContactState c : s.state) states.push_back(static_cast<std::int8_t>(c));
  }
  Columns trace;
  for (const std::vector<double>& row : run.controller_trace) trace.add("values", row.data(), row.size());
  return {{"status", static_cast<int>(run.status)},
          {"reason", run.reason},
          {"t_end", run.t_end},
          {"ledger", put(run.ledger, ledger_fields)},
          {"ledger_tolerance", run.ledger_tolerance_J},
          {"stats", put(run.stats, stats_fields)},
          {"ticks", put(run.ticks, tick_fields)},
          {"series", series.to_json(run.series.size())},
          {"states", bytes_of(states)},
          {"controller_trace", trace.to_json(run.controller_trace.size())},
          {"controller_trace_names", run.controller_trace_names},
          {"wall_time", run.wall_time_s}};
}

Run run_from_json(const json& j) {
  Run run;
  run.status = static_cast<RunStatus>(j.at("status").get<int>());
  j.at("reason").get_to(run.reason);
  j.at("t_end").get_to(run.t_end);
  get(j.at("ledger"), run.ledger, ledger_fields);
  j.at("ledger_tolerance").get_to(run.ledger_tolerance_J);
  get(j.at("stats"), run.stats, stats_fields);
  get(j.at("ticks"), run.ticks, tick_fields);
  const std::size_t rows = j.at("series").at("rows").get<std::size_t>();
  const ColumnReader series(j.at("series"));
  const std::vector<std::int8_t> states = values_of<std::int8_t>(j.at("states"));
  if (rows > 0 && states.size() % rows != 0) throw std::runtime_error("a run's record: contact states of another length");
  const std::size_t segments = rows > 0 ? states.size() / rows : 0;
  run.series.resize(rows);
  for (std::size_t r = 0; r < rows; ++r) {
    Sample& s = run.series[r];
    sample_fields(s, [&](const std::string& key, auto& v) {
      const double* row = series.row(key, r);
      if constexpr (std::is_same_v<std::decay_t<decltype(v)>, double>) {
        v = *row;
      } else {
        v.assign(row, row + series.width.at(key));
      }
    });
    for (std::size_t i = 0; i < segments; ++i) s.state.push_back(static_cast<ContactState>(states[r * segments + i]));
  }
  const std::size_t trace_rows = j.at("controller_trace").at("rows").get<std::size_t>();
  const ColumnReader trace(j.at("controller_trace"));
  for (std::size_t r = 0; r < trace_rows; ++r) {
    const double* row = trace.row("values", r);
    run.controller_trace.emplace_back(row, row + trace.width.at("values"));
  }
  j.at("controller_trace_names").get_to(run.controller_trace_names);
  j.at("wall_time").get_to(run.wall_time_s);
  return run;
}

}  // namespace wormtune
