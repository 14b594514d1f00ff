#include "optim/reproduce/reproduce.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <iomanip>
#include <optional>
#include <sstream>

#include "io/output_lock.h"
#include "io/results.h"
#include "optim/reproduce/plan_fit.h"
#include "wormtune/pipe.h"

namespace wormtune {
namespace {

using nlohmann::json;

// ---- The comparison ---------------------------------------------------------------------

struct PaperValue {
  double value;
  const char* text;  // as the paper states it, e.g. "> 30"
};

// A quantity of the paper's Table 3 and how ours is measured.
struct Quantity {
  const char* key;
  const char* label;
  const char* unit;
  const char* pipe;    // the runs it is read from
  const char* metric;  // their summary.json key
  double scale;        // from the metric's unit to `unit`
  int digits;          // decimals in the tables
  const char* source;  // how the metric is computed (metrics.h)
  std::optional<PaperValue> paper_A, paper_C;
};

const std::array<Quantity, 6> kQuantities{{
    {"speed_straight", "speed, straight pipe", "mm/s", "straight", "speed_mps", 1e3, 0,
     "least-squares slope of the COM over time after the ramp, straight-pipe runs",
     PaperValue{100, "100"}, PaperValue{160, "160"}},
    {"speed_narrowing", "speed, COM in the narrowing", "mm/s", "paper_narrowing",
     "speed_narrowing_mps", 1e3, 0,
     "slope of the COM over the ticks with the COM inside the narrowing, narrowing-pipe runs",
     PaperValue{90, "90"}, PaperValue{110, "110"}},
    {"slip_loss", "slip loss over the 1.6 m trial", "J", "paper_narrowing", "slip_loss_J", 1, 1,
     "work against friction (eq. 4) over the whole run, which ends when the head leaves the "
     "pipe or at sim.duration_s, narrowing-pipe runs",
     PaperValue{15, "15"}, PaperValue{9, "9"}},
    {"cot_steady", "steady COT, straight pipe", "J/(kg m)", "straight", "cot_steady_J_per_kg_m", 1,
     2, "slip loss over COM progress over M = (n+1) m after the ramp (eq. 17), straight-pipe runs",
     PaperValue{0.4, "0.4"}, PaperValue{0.1, "0.1"}},
    {"cot_max", "max COT over 1 s, narrowing pipe", "J/(kg m)", "paper_narrowing",
     "cot_max_J_per_kg_m", 1, 1,
     "largest eq. 17 over the 1 s windows starting at each tick after the ramp, narrowing-pipe "
     "runs",
     PaperValue{30, "> 30"}, PaperValue{10, "10"}},
    {"distance", "COM travel over the trial (context)", "m", "paper_narrowing", "distance_m", 1, 2,
     "COM at the end minus COM at the start, narrowing-pipe runs", std::nullopt, std::nullopt},
}};

// The paper's ratios of C to A (docs/model.md section 6).
struct Ratio {
  const char* quantity;
  double paper;
};
constexpr std::array<Ratio, 3> kRatios{
    {{"slip_loss", 0.60}, {"cot_steady", 0.25}, {"cot_max", 0.30}}};

json paper_json(const std::optional<PaperValue>& v) {
  if (!v) return nullptr;
  return {{"value", v->value}, {"text", v->text}};
}

// Mean, sample sd and the values; `runs` counts the runs they could have come from.
json stats(const std::vector<double>& values, std::size_t runs) {
  json s = {
      {"n", values.size()}, {"runs", runs}, {"mean", nullptr}, {"sd", nullptr}, {"values", values}};
  if (values.empty()) return s;
  double mean = 0;
  for (double v : values) mean += v / static_cast<double>(values.size());
  s["mean"] = mean;
  if (values.size() > 1) {
    double ss = 0;
    for (double v : values) ss += (v - mean) * (v - mean);
    s["sd"] = std::sqrt(ss / static_cast<double>(values.size() - 1));
  }
  return s;
}

json quantity_json(const Quantity& q, const Plan& plan, const std::vector<PlannedRun>& runs,
                   const std::vector<RunOutcome>& outcomes) {
  json ours = json::object();
  for (std::size_t e = 0; e < plan.entries.size(); ++e) {
    std::vector<double> values;
    std::size_t count = 0;
    for (std::size_t r = 0; r < runs.size(); ++r) {
      if (runs[r].entry != e || runs[r].pipe != q.pipe) continue;
      ++count;
      const json& value = outcomes[r].summary.value(q.metric, json());
      if (outcomes[r].ok() && value.is_number()) values.push_back(value.get<double>() * q.scale);
    }
    ours[plan.entries[e].name] = stats(values, count);
  }
  return {{"key", q.key},
          {"label", q.label},
          {"unit", q.unit},
          {"pipe", q.pipe},
          {"metric", q.metric},
          {"scale", q.scale},
          {"digits", q.digits},
          {"source", q.source},
          {"paper", {{"A", paper_json(q.paper_A)}, {"C", paper_json(q.paper_C)}}},
          {"ours", ours}};
}

// Ours: the ratio of means of every paper-C entry to every paper-A entry.
json ratio_json(const Ratio& ratio, const Plan& plan, const json& quantities) {
  const auto q = std::find_if(quantities.begin(), quantities.end(),
                              [&](const json& j) { return j["key"] == ratio.quantity; });
  json ours = json::array();
  for (const PlanEntry& c : plan.entries) {
    if (c.paper != "C") continue;
    for (const PlanEntry& a : plan.entries) {
      if (a.paper != "A") continue;
      const json& num = (*q)["ours"][c.name]["mean"];
      const json& den = (*q)["ours"][a.name]["mean"];
      json value = nullptr;
      if (num.is_number() && den.is_number() && den.get<double>() != 0) {
        value = num.get<double>() / den.get<double>();
      }
      ours.push_back({{"numerator", c.name}, {"denominator", a.name}, {"value", value}});
    }
  }
  return {{"quantity", ratio.quantity},
          {"label", (*q)["label"]},
          {"paper", ratio.paper},
          {"ours", ours}};
}

// Ours: every paper-C entry's mean minus every other entry's, with the standard error of
// that difference, sqrt(sd_c^2/n_c + sd_o^2/n_o) (null unless both have a spread): how
// far apart the controllers are against what their seeds resolve.
json difference_json(const Plan& plan, const json& quantity) {
  json ours = json::array();
  for (const PlanEntry& c : plan.entries) {
    if (c.paper != "C") continue;
    const json& sc = quantity["ours"][c.name];
    for (const PlanEntry& o : plan.entries) {
      if (o.name == c.name) continue;
      const json& so = quantity["ours"][o.name];
      json value = nullptr, se = nullptr;
      if (sc["mean"].is_number() && so["mean"].is_number()) {
        value = sc["mean"].get<double>() - so["mean"].get<double>();
      }
      if (sc["sd"].is_number() && so["sd"].is_number()) {
        const double vc = sc["sd"].get<double>(), vo = so["sd"].get<double>();
        se = std::sqrt(vc * vc / sc["n"].get<double>() + vo * vo / so["n"].get<double>());
      }
      ours.push_back({{"minuend", c.name}, {"subtrahend", o.name}, {"value", value}, {"se", se}});
    }
  }
  return {{"quantity", quantity["key"]},
          {"label", quantity["label"]},
          {"unit", quantity["unit"]},
          {"digits", quantity["digits"]},
          {"ours", ours}};
}

json entries_json(const Plan& plan) {
  json entries = json::array();
  for (const PlanEntry& e : plan.entries) {
    const bool shc = e.controller.type == "shc" || e.controller.type == "shc_feedback";
    entries.push_back({{"name", e.name},
                       {"label", e.label},
                       {"paper", e.paper.empty() ? json() : json(e.paper)},
                       {"type", e.controller.type},
                       {"stochastic", is_stochastic(e.controller)},
                       {"per_seed", runs_per_seed(plan, e)},
                       {"activation_threshold", shc ? json(e.controller.shc.threshold) : json()}});
  }
  return entries;
}

json runs_json(const Plan& plan, const std::vector<PlannedRun>& runs,
               const std::vector<RunOutcome>& outcomes) {
  json index = json::array();
  for (std::size_t r = 0; r < runs.size(); ++r) {
    const json& s = outcomes[r].summary;
    const BodyConfig& body = runs[r].config.body;
    index.push_back({{"name", runs[r].name},
                     {"entry", plan.entries[runs[r].entry].name},
                     {"pipe", runs[r].pipe},
                     {"seed", runs[r].seed ? json(*runs[r].seed) : json()},
                     {"start_m", body.start_m},
                     {"status", s.value("status", "")},
                     {"reason", s.value("reason", "")},
                     {"narrowings_m", Pipe(runs[r].config.pipe).features()},
                     {"total_mass_kg", (body.segments + 1) * body.node_mass_kg}});
  }
  return index;
}

// ---- Markdown ---------------------------------------------------------------------------

// "118", "118 ± 3 (n=5)", "118 (n=1 of 5)", "n/a"; "-" where the entry has no such run.
std::string cell(const json& s, int digits) {
  const auto n = s["n"].get<std::size_t>(), runs = s["runs"].get<std::size_t>();
  if (runs == 0) return "-";
  if (n == 0) return "n/a";
  std::string text = fixed(s["mean"].get<double>(), digits);
  if (s["sd"].is_number()) text += " ± " + fixed(s["sd"].get<double>(), digits);
  if (runs > 1) {
    text += " (n=" + std::to_string(n) + (n < runs ? " of " + std::to_string(runs) : "") + ")";
  }
  return text;
}

std::string row(const std::vector<std::string>& cells) {
  std::string s = "|";
  for (const auto& c : cells) s += " " + c + " |";
  return s + "\n";
}

std::string quantities_table(const json& comparison) {
  std::vector<std::string> header = {"quantity", "unit", "paper A", "paper C"};
  for (const json& e : comparison["entries"]) header.push_back(e["name"].get<std::string>());
  std::string md = row(header) + row(std::vector<std::string>(header.size(), "---"));
  for (const json& q : comparison["quantities"]) {
    std::vector<std::string> cells = {q["label"].get<std::string>(), q["unit"].get<std::string>()};
    for (const char* column : {"A", "C"}) {
      const json& p = q["paper"][column];
      cells.push_back(p.is_null() ? "" : p["text"].get<std::string>());
    }
    for (const json& e : comparison["entries"]) {
      cells.push_back(cell(q["ours"][e["name"].get<std::string>()], q["digits"].get<int>()));
    }
    md += row(cells);
  }
  return md;
}

std::string ratios_table(const json& comparison) {
  const json& ratios = comparison["ratios"];
  if (ratios.empty() || ratios.front()["ours"].empty()) return "";
  std::vector<std::string> header = {"ratio", "paper C / A"};
  for (const json& pair : ratios.front()["ours"]) {
    header.push_back(pair["numerator"].get<std::string>() + " / " +
                     pair["denominator"].get<std::string>());
  }
  std::string md = row(header) + row(std::vector<std::string>(header.size(), "---"));
  for (const json& r : ratios) {
    std::vector<std::string> cells = {r["label"].get<std::string>(),
                                      fixed(r["paper"].get<double>(), 2)};
    for (const json& pair : r["ours"]) {
      cells.push_back(pair["value"].is_null() ? "n/a" : fixed(pair["value"].get<double>(), 2));
    }
    md += row(cells);
  }
  return md;
}

std::string signed_fixed(double v, int digits) { return (v > 0 ? "+" : "") + fixed(v, digits); }

std::string differences_table(const json& comparison) {
  const json& differences = comparison["differences"];
  if (differences.empty() || differences.front()["ours"].empty()) return "";
  std::vector<std::string> header = {"difference", "unit"};
  for (const json& pair : differences.front()["ours"]) {
    header.push_back(pair["minuend"].get<std::string>() + " - " +
                     pair["subtrahend"].get<std::string>());
  }
  std::string md = row(header) + row(std::vector<std::string>(header.size(), "---"));
  for (const json& d : differences) {
    std::vector<std::string> cells = {d["label"].get<std::string>(), d["unit"].get<std::string>()};
    const int digits = d["digits"].get<int>() + 1;  // a difference needs a digit more
    for (const json& pair : d["ours"]) {
      std::string text =
          pair["value"].is_null() ? "n/a" : signed_fixed(pair["value"].get<double>(), digits);
      if (pair["se"].is_number()) text += " ± " + fixed(pair["se"].get<double>(), digits);
      cells.push_back(text);
    }
    md += row(cells);
  }
  return md;
}

// "52.75 ± 0.16"
std::string with_error(const json& estimate, int digits) {
  if (estimate.is_null()) return "none";
  return fixed(estimate["value"].get<double>(), digits) + " ± " + fixed(estimate["se"].get<double>(), digits);
}

// "52.9 ± 4.4 [44.0, 60.4]"
std::string spread(const json& s, int digits) {
  return fixed(s["mean"].get<double>(), digits) + " ± " + fixed(s["sd"].get<double>(), digits) + " [" +
         fixed(s["min"].get<double>(), digits) + ", " + fixed(s["max"].get<double>(), digits) + "]";
}

// Each fitted entry's fit beside the paper's (section 5.1).
std::string fits_table(const json& comparison) {
  std::string md;
  for (const json& fit : comparison.value("fits", json::array())) {
    md += "Fit of " + fit["entry"].get<std::string>() + " to " + fit["source"].get<std::string>() +
          "'s segment " + std::to_string(fit["segment"].get<int>()) + " in " + fit["pipe"].get<std::string>() +
          ", pooled over " + std::to_string(fit["seeds"].size()) + " seeds (" + fit["file"].get<std::string>() + ")";
    if (fit["status"] != "ok") {
      md += ": failed, " + fit["reason"].get<std::string>() + "\n";
      continue;
    }
    const auto& w = fit["window_s"];
    md += ", window " + fixed(w[0].get<double>(), 2) + "-" + fixed(w[1].get<double>(), 2) + " s, R^2 = " +
          fixed(fit["r2"].get<double>(), 2) + ", RMSE = " + fixed(fit["rmse_N"].get<double>(), 1) + " N:\n\n" +
          row({"parameter", "paper", "pooled fit ± se", "seeds' own fits: mean ± sd [min, max]"}) +
          row({"---", "---", "---", "---"});
    struct Param {
      const char *key, *label, *paper;
      int digits;
    };
    for (const Param& p : {Param{"A_N", "A, N", "70", 2}, Param{"b_N", "b, N", "7.5", 2},
                           Param{"c_N", "c (clip), N", "50", 2}, Param{"f_Hz", "f, Hz", "0.95", 4}}) {
      const json& e = fit[p.key];
      md += row({p.label, p.paper, with_error(e, p.digits), e.is_null() ? "" : spread(e["over_seeds"], p.digits - 1)});
    }
    for (const char* key : {"b_over_A", "c_over_A"}) {
      const json& q = fit[key];
      md += row({key == std::string("b_over_A") ? "b/A" : "c/A", fixed(q["paper"].get<double>(), 2),
                 q["value"].is_null() ? "none" : fixed(q["value"].get<double>(), 3), spread(q["over_seeds"], 2)});
    }
    md += row({"waves", "2", fixed(fit["waves"].get<double>(), 2) + " (the first seed's segments)", ""});
  }
  return md;
}

std::string entries_list(const json& comparison) {
  std::string md;
  for (const json& e : comparison["entries"]) {
    const std::string label = e["label"].get<std::string>();
    md += "- **" + e["name"].get<std::string>() + "**: " + label + (label.empty() ? "" : " ") +
          "(controller.type " + e["type"].get<std::string>() +
          (e["stochastic"].get<bool>() ? ", one run per seed"
           : e["per_seed"].get<bool>() ? ", one run per seed's start offset"
                                        : "") +
          (e["paper"].is_null() ? ""
                                : "; compared with the paper's " + e["paper"].get<std::string>()) +
          ")\n";
  }
  return md;
}

std::string sources_list(const json& comparison) {
  std::string md;
  for (const json& q : comparison["quantities"]) {
    md += "- " + q["label"].get<std::string>() + ": `" + q["metric"].get<std::string>() + "`, " +
          q["source"].get<std::string>() + ".\n";
  }
  return md +
         "- Ratios: mean of the C entry over mean of the A entry.\n"
         "- Differences: mean of the C entry minus mean of the other, ± the standard error of "
         "that difference, sqrt(sd^2/n + sd'^2/n'); a difference within about two of them is "
         "not resolved by the seeds.\n";
}

// How the seeds' runs differ in their start, for the introduction; "" without offsets.
std::string start_offsets(const json& comparison) {
  const double offset = comparison["start_offset_m"].get<double>();
  if (offset == 0.0) return " for the noise-driven controllers";
  std::ostringstream um;
  um << offset * 1e6;
  return " (the k-th seed's runs, k = 0, 1, ..., start k × " + um.str() +
         " µm further along the pipe, so that the deterministic controllers get a spread too: "
         "the round-off sensitivity of the stick/slip decisions)";
}

std::string failures_list(const json& comparison) {
  std::string md;
  for (const json& r : comparison["runs"]) {
    if (r["status"] == "ok") continue;
    md += "- " + r["name"].get<std::string>() + ": " + r["status"].get<std::string>() + " (" +
          r["reason"].get<std::string>() + ")\n";
  }
  return md;
}

// The hand-written part of comparison.md: the lead edits this prose; the tables above it
// are generated.
constexpr const char* kDifferencesExplained = R"(## Differences explained

<!-- Hand-written: this text is kDifferencesExplained in optim/reproduce/reproduce.cc; the tables
     above are generated from the runs. -->

docs/model.md section 6: a reproduction from this reconstruction will not hit the paper's
numbers exactly; it must show the same ordering and similar ratios, and say where and why
it differs.

**Ordering: reproduced against A for slip and cost of transport, not for speed; B and C
are not separated.** Both SHC controllers lose far less energy to slip than A: C/A is
about 0.7 against eq. 6's A and about 0.5 against A with C's force range (paper 0.6), but
0.95 against the sine fitted to C itself (A_fit, below); C's
steady COT is about 0.4 of A's (paper 0.25) and its peak COT about 0.8 (paper 0.3; a
ratio of two maxima, the noisiest figure here). Over 20 seeds B and C lose the same
energy to slip (C - B = +0.01 +- 0.12 J in the table of differences), against a gap to A
of 2.6 J: the paper's B lay between A and C, ours does not; in steady COT B is even a
little better (C - B = +0.06 +- 0.02 J/(kg m)). The gain over A comes from the SHC's
anchor and progress modes, most of it while the head enters and crosses the converging
half of the narrowing. The feedback does what it is meant to as the head enters the
narrowing (COM 0.46-0.7 m: 0.8 J of slip against B's 1.2 J), gives it back over the rest
of the trial (4.2 against 3.8 J), and slows the worm in the narrowing (122 +- 9 against
B's 144 +- 9 and A's 126 mm/s). These are hand-set gains:
the slip gain P_s is 5e5 N/(m s) instead of the paper's 5e6 (docs/controllers.md),
since pressing a slipping anchor harder only adds friction work here (with 5e6, C/A
was 0.75 and C 7% slower than A in the straight pipe); tuning them is the optimisers'
job. C is about as fast as A in the straight pipe (159 against 160 mm/s, C - A = -1.1 +-
1.0), not faster as in the paper (160 against 100): our A is much better than the
paper's, 160 instead of 100 mm/s with half its slip loss. On an exact contact model an
open-loop sine already anchors almost without slip in a straight pipe.

**A's force range.** The paper says A was fit to C's output forces, so that A and C share
the force range -80..50 N, yet eq. 6's constants (A = 70 N, b = 7.5 N, clip 50 N) span
-62.5..50 N (docs/model.md section 6, AMBIGUOUS). Both are run: `A` with eq. 6's constants,
`A_C_range` with eq. 6's waveform stretched onto -80..50 N (A = 80.9 N, b = 0.9 N,
clip 50 N). With that range the paper's other two fit results, a clip at 70% of the
amplitude and a mean at 10% of it, cannot both hold. Pressing harder (C's range) costs A
slip in the narrowing (about 10.0 against 7.6 J), which brings it nearer the paper's
15 J; the C/A slip ratio moves from about 0.7 to about 0.5 with the choice, on either
side of the paper's 0.6.

**A fitted to our C (`A_fit`): the paper's own pipeline.** Section 5.1 obtained A by a
least-squares fit of a clipped sine to C's force on segment 6. A_fit does that with our C
before it runs: segment 6 of C's 20 narrowing-pipe runs, read from their series.csv
(10 ms samples), from two periods after the ramp to where the first head leaves the pipe
(4.0-7.6 s), pooled (shared A, b, clip; a frequency and a phase per seed), the wave count
from the phases of seed 1's twelve segments (fit_A_fit.json; `wormtune fit-sine`,
docs/fit-sine.md). It gives A = 53.7 N, b = 7.7 N, clip 41.6 N, 0.97 Hz, 1.93 waves:
b/A = 0.14 (seeds 0.14 +- 0.07) against the paper's 0.10 and c/A = 0.77 (seeds 0.78 +-
0.07) against 0.70. Our C's force is not a clipped sine: it ramps up and down almost
linearly, holds at the 50 N limit, anchors at -50..-80 N with the servo's dips, and its
cycles vary in length (the seeds' rates spread over 0.92-1.03 Hz). A least-squares sine of
one frequency takes the fundamental, whose amplitude is below the signal's swing (R^2 =
0.75, RMSE 19 N), so A comes out below the paper's 70 N and the clip at 42 N, where it best
matches plateaus of different heights; b, the least well determined (seed sd 4 N), moves
with the share of a cycle C spends anchoring. The standard errors in the fit table treat
the residuals as independent, which the residuals of a smooth misfit are not: fit-sine's
fit of every 1 ms tick of the same runs gives A = 52.8 +- 0.2 N, 2 of these standard errors
away; the seeds' spread is the honest uncertainty. The paper's A = 70 N with a clip at
50 N and a trough at -62.5 N is not what a least-squares fit to C's -80..50 N output gives
either, and we cannot tell how the paper weighted its fit.

Closing the loop, C against the sine fitted to it loses 5.0 against 5.3 J to slip in the
narrowing pipe (C/A_fit = 0.95, C - A_fit = -0.27 +- 0.11 J), where the paper's A lost
15 J against C's 9 J (0.60). Among our sines slip grows with the force swing: A_fit swings
over 88 N (-46..42 N) and loses 5.3 J, eq. 6's A over 112.5 N and 7.6 J, A_C_range over
130 N and 10.0 J. A fit that keeps only C's fundamental also drops the swing that makes an
open-loop sine slip, so against its own fit C keeps the paper's advantage in the straight
pipe's steady COT (0.37 against 1.10 J/(kg m), a third; the paper's C/A 0.25) but not in
the narrowing: there A_fit is as fast (125 against C's 122 mm/s) and its worst second
costs less (11.7 against 13.1 J/(kg m); paper 0.30). In the straight pipe A_fit is the
fastest controller (170 mm/s). Our reading, not tested here: what C gains over a sine
is its anchor mode (the slip and normal-force servo of eqs. 10-13), which no fitted
waveform carries over; against eq. 6's larger swing that gain shows, against its own
fundamental hardly.

**Contact solver and time step.** The paper resolves contacts by Newton iterations, state
guessing and step halving on a backward-difference step whose numerical damping enters
its energies (Appendix 9.2-9.3). Ours solves the Coulomb complementarity exactly at every
step with an energy-consistent scheme: the numerical dissipation of every run is
round-off (`numerical_dissipation_J`), and mean speed and slip loss change by under 2%
between 1 ms and 62.5 us steps (docs/measured.md, "Convergence with the step"). A backward-Euler
step drains actuator work as numerical damping and smears sticking contacts into creep;
both slow a gait and add apparent slip, which is where we expect most of the difference
in A's speed and slip loss to come from. Peak normal forces are reported as 1 ms means (a
few hundred N), not per-step peaks, which on a rigid wall scale like 1/dt (the paper's
~1000 N).

**Metric windows.** Speeds are least-squares COM slopes after the 2 s start-up ramp, COT
windows are 1 s long and start at every control tick after the ramp, the steady COT is
taken over the straight pipe's post-ramp part; the paper read slopes and windows off its
figures. The max COT depends on where the worst second falls, so it scatters most over
seeds.

**Pipe shape and trial length.** The narrowing's profile is not given; ours is a raised
cosine from 38 to 27 mm over 0.7..1.016 m (docs/model.md section 3, AMBIGUOUS). Every run
ends when the head leaves the 1.6 m pipe (8-9 s here, the paper's trial about 14 s at
its lower speeds), so "slip loss over the trial" covers the same stretch of pipe for
every controller.

**Seeds and start offsets.** Every controller runs once per seed (20 seeds), and the k-th
seed's runs start k x 0.1 um further along the pipe. B and C draw their noise from the
seed; the offsets give the deterministic A a spread too. A contact that sticks or slips by
a hair changes the rest of a trial, so the stick/slip decisions turn round-off into a
spread: in the narrowing pipe A's slip loss scatters by about 0.1 J and its speed by about
1% over the offsets, while in the straight pipe an offset is a mere translation and A's
runs agree to round-off. C's feedback passes the body's sensitivity on to the SHC's
timing: with the same seed, an offset of 0.1-1.9 um alone moves C's slip loss by 0.26 J
(median over 19 seeds; up to 1.3 J), B's by 0.07 J (measured at 0.5.0). The default
damper (0.1 N s/m, 3-7% of the actuator work) cuts that by 2.5x (0.65 J for C without
it). Compare controllers on
differences larger than their standard errors, sd / sqrt(n).
)";

}  // namespace

// ---- Plans ------------------------------------------------------------------------------

Plan default_plan() {
  // base: config.h's defaults, the paper's body (with the default damper), friction,
  // contact rule and times.
  Plan plan;
  // Over 20 seeds the mean slip loss of B and of C is known to about 0.1 J: five seeds left
  // C's 0.5 J spread undecided against B.
  plan.seeds = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20};
  plan.start_offset_m = 1e-7;
  const std::vector<PlanPipe> pipes = default_pipes();

  ControllerConfig a;  // the defaults are eq. 6: A = 70 N, b = 7.5 N, clip 50 N, 0.95 Hz, 2 waves
  // Eq. 6's waveform mapped affinely onto C's range -80..50 N: the clip stays at 50 N and
  // b - A = -80 N with (clip - b)/A = 42.5/70 as in eq. 6, so the same share of each cycle is
  // clipped. The paper's other fit results (clip at 70% of A, b at 10% of A) cannot both
  // hold with this range: clip/A = 0.62, b/A = 0.01 here.
  ControllerConfig a_range = a;
  a_range.sine.amplitude_N = 80.9;
  a_range.sine.offset_N = 0.9;
  ControllerConfig b;
  b.type = "shc";
  ControllerConfig c;
  c.type = "shc_feedback";

  plan.entries = {
      {"A", "clipped sine, eq. 6 (-62.5..50 N)", "A", a, pipes, std::nullopt},
      {"A_C_range", "clipped sine over C's force range (-80..50 N)", "A", a_range, pipes, std::nullopt},
      {"B", "SHC, no feedback", "", b, pipes, std::nullopt},
      {"C", "SHC with contact-force feedback", "C", c, pipes, std::nullopt},
      // The paper's own pipeline (section 5.1): A fitted to C's segment 6 before it runs.
      {"A_fit", "clipped sine fitted to C's segment 6 (narrowing pipe, every seed)", "A", a, pipes,
       PlanFit{.entry = "C", .segment = 6, .pipe = "paper_narrowing"}},
  };
  return plan;
}

// ---- Reproduction -----------------------------------------------------------------------

bool Reproduction::all_ok() const {
  return std::all_of(outcomes.begin(), outcomes.end(), [](const RunOutcome& o) { return o.ok(); });
}

Reproduction reproduce(const Plan& plan, const ReproduceOptions& options) {
  Reproduction r;
  r.runs = expand(plan, options.out);  // an invalid plan leaves no directory behind
  // Shards run at once into one directory, each its own runs: each takes its own lock.
  const OutputLock lock(options.out, "reproduce",
                        options.shard ? OutputLock::shard_lock_name(options.shard->index, options.shard->count)
                                      : OutputLock::kFileName);
  prepare_output_dir(options.out);
  remove_earlier_results(options.out, {"comparison.json", "comparison.md"});
  r.outcomes.resize(r.runs.size());
  std::size_t finished = 0;  // runs of earlier stages, for the progress count
  // Runs the runs that `in_stage` picks on the one shared runner.
  const auto run_stage = [&](const auto& in_stage) {
    std::vector<std::size_t> picked;
    for (std::size_t i = 0, k = 0; i < r.runs.size(); ++i) {
      if (in_stage(r.runs[i]) && (!options.shard || options.shard->holds(k++))) picked.push_back(i);
    }
    r.ran.insert(r.ran.end(), picked.begin(), picked.end());
    std::vector<RunSpec> specs;
    for (std::size_t i : picked) specs.push_back(r.runs[i]);
    RunnerOptions runner{.jobs = options.jobs, .write_files = true, .progress = {}, .simulate = options.simulate};
    if (options.progress) {
      runner.progress = [&](std::size_t i, const RunOutcome& outcome, std::size_t done, std::size_t) {
        options.progress(r.runs[picked[i]], outcome, finished + done, options.shard ? picked.size() : r.runs.size());
      };
    }
    const std::vector<RunOutcome> outcomes = run_all(specs, runner);
    for (std::size_t k = 0; k < picked.size(); ++k) r.outcomes[picked[k]] = outcomes[k];
    finished += picked.size();
  };

  // Stage one: every entry but the fitted ones. Then the fits, and the fitted sines' runs.
  run_stage([&](const PlannedRun& run) { return !plan.entries[run.entry].fit; });
  if (options.shard) return r;
  Plan fitted = plan;
  json fits = json::array();
  std::vector<bool> fit_ok(plan.entries.size(), false);
  for (std::size_t e = 0; e < plan.entries.size(); ++e) {
    if (!plan.entries[e].fit) continue;
    const EntryFit fit = fit_entry(plan, e, r.runs, r.outcomes);
    write_atomic(options.out / fit_file_name(plan.entries[e]), dump(fit.file));
    fits.push_back(fit.summary);
    if (fit.report) fitted.entries[e].controller.sine = fit.report->fitted;
    fit_ok[e] = fit.report.has_value();
  }
  r.runs = expand(fitted, options.out);  // the same runs in the same order, fitted
  run_stage([&](const PlannedRun& run) { return fit_ok[run.entry]; });
  for (std::size_t i = 0; i < r.runs.size(); ++i) {
    if (plan.entries[r.runs[i].entry].fit && !fit_ok[r.runs[i].entry]) {
      r.outcomes[i].summary = {{"status", "fit_failed"},
                               {"reason", "the sine could not be fitted; see " +
                                              fit_file_name(plan.entries[r.runs[i].entry])}};
    }
  }

  r.comparison = compare(fitted, r.runs, r.outcomes, fits);
  write_atomic(options.out / "comparison.json", dump(r.comparison));
  write_atomic(options.out / "comparison.md", comparison_markdown(r.comparison));
  return r;
}

nlohmann::json compare(const Plan& plan, const std::vector<PlannedRun>& runs,
                       const std::vector<RunOutcome>& outcomes, const nlohmann::json& fits) {
  json quantities = json::array();
  for (const Quantity& q : kQuantities) {
    quantities.push_back(quantity_json(q, plan, runs, outcomes));
  }
  json ratios = json::array();
  for (const Ratio& ratio : kRatios) ratios.push_back(ratio_json(ratio, plan, quantities));
  json differences = json::array();
  for (const json& q : quantities) differences.push_back(difference_json(plan, q));
  return {{"paper", "Daltorio et al. 2013, Table 3 and Section 6 (docs/model.md section 6)"},
          {"seeds", plan.seeds},
          {"start_offset_m", plan.start_offset_m},
          {"entries", entries_json(plan)},
          {"runs", runs_json(plan, runs, outcomes)},
          {"quantities", quantities},
          {"ratios", ratios},
          {"differences", differences},
          {"fits", fits}};
}

std::string comparison_tables(const nlohmann::json& comparison) {
  std::string md = quantities_table(comparison);
  for (const std::string& table : {ratios_table(comparison), differences_table(comparison), fits_table(comparison)}) {
    if (!table.empty()) md += "\n" + table;
  }
  return md;
}

std::string comparison_markdown(const nlohmann::json& comparison) {
  const std::string failures = failures_list(comparison);
  return "# Reproduction of Daltorio et al. 2013, Table 3\n\n"
         "Generated by `wormtune reproduce` from " +
         std::to_string(comparison["runs"].size()) +
         " runs, each in its own directory beside this file. Values are the mean ± sample sd "
         "over the seeds" + start_offsets(comparison) +
         "; n counts the runs that finished (status ok) and have the metric.\n\n" +
         comparison_tables(comparison) + "\n## Controllers\n\n" + entries_list(comparison) +
         "\n## How each value is measured\n\n" + sources_list(comparison) +
         (failures.empty() ? "" : "\n## Failed runs\n\n" + failures) + "\n" + kDifferencesExplained;
}

}  // namespace wormtune
