// wormtune config --defaults: the full default config as YAML, every key with its comment
// (what it means, its unit, the values it allows); --markdown: the same as a table.
#include <iostream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "commands.h"
#include "wormtune/config.h"
#include "wormtune/config_yaml.h"

namespace wormtune::cli {

namespace {

// What each key means, with its unit. config_defaults() fails on a key missing here, so a
// new key needs its line (the cli_config_defaults test runs it).
const std::map<std::string, std::string> kMeaning = {
    {"seed", "seeds every random stream (the SHC noise): same config + seed = same output, bit for bit"},
    {"body.segments", "n rhombus segments, n + 1 nodes; node 0 is the tail"},
    {"body.node_mass_kg", "mass of every node, kg"},
    {"body.link_length_m", "l0, the rhombus' link = its rest length, m; lengths live in (0, 2 l0)"},
    {"body.spring_K_N", "K of the axial spring S(l) = K tan(pi/2 (l - l0)/l0), N (eq. 2)"},
    {"body.torsion_k_Nm_per_rad", "torsion spring between adjacent rhombi, N m/rad"},
    {"body.damping_Ns_per_m", "viscous damper on every segment's dl/dt, N s/m (0: the paper's undamped body)"},
    {"body.initial_length_m", "every segment's length at t = 0, m (the worm starts at rest, off the wall)"},
    {"body.start_m", "the tail's position at t = 0, m"},
    {"friction.mu_static", "static coefficient, for contacts that were sticking"},
    {"friction.mu_kinetic", "sliding coefficient (<= mu_static)"},
    {"friction.mu_kinetic_backward", "sliding coefficient backward; < 0: equal to mu_kinetic (isotropic)"},
    {"pipe.preset", "straight, or paper_narrowing (1.6 m, 38 mm, a raised cosine to 27 mm on [0.7, 1.016] m); "
                    "explicit pipe keys override it"},
    {"pipe.length_m", "the pipe's length, m; the run stops when the head leaves it (sim.stop_at_pipe_end)"},
    {"pipe.radius_m", "base radius, m"},
    {"pipe.narrowings", "raised-cosine changes of the radius, m; min_radius_m above radius_m makes a widening"},
    {"pipe.table", "a piecewise-linear profile [x_m, r_m] that replaces the above"},
    {"contact.new_contact_rule", "paper: a new contact slides if its contact point moves faster than the speed "
                                 "below, else sticks; complementarity: it takes the Coulomb solution with mu_kinetic"},
    {"contact.new_contact_slide_speed_mps", "the paper's 1e-4 l0 per 1 ms step, as a speed, m/s"},
    {"controller.type", "sine (A), shc (B), shc_feedback (C), playback (a force table, open loop), or "
                        "gait_follower (D: a gait of wormtune gait, closed loop; docs/follower.md)"},
    {"controller.sine.amplitude_N", "A of eq. 6, F_i = min(clip, A sin(2 pi (f t + w i/n)) + b), N"},
    {"controller.sine.offset_N", "b of eq. 6, N"},
    {"controller.sine.clip_N", "the clip of eq. 6, N"},
    {"controller.sine.frequency_Hz", "f of eq. 6, Hz"},
    {"controller.sine.waves", "w of eq. 6, waves along the body; negative reverses the wave"},
    {"controller.sine.ramp_s", "the amplitude rises linearly from 0 over this long, s (every controller's "
                               "metrics start after it)"},
    {"controller.sine.ramp_offset", "whether the offset ramps with the amplitude"},
    {"controller.shc.alpha_per_s", "alpha of the SHC network (eqs. 7-9), 1/s"},
    {"controller.shc.gamma", "gamma of eq. 8: the inhibition between nodes"},
    {"controller.shc.zeta", "zeta of eq. 8: the weak coupling half a wave on"},
    {"controller.shc.eps", "the SHC noise eps (B's constant noise; C adds its feedback to it)"},
    {"controller.shc.threshold", "a node is active (its segment anchors) while a_i is above this"},
    {"controller.shc.waves", "waves along the body in B and C; body.segments must be a multiple, >= 4 per wave"},
    {"controller.anchor.G_max_N", "the onset/exit jump G at the head segment (0 at the tail), N (eqs. 11, 13)"},
    {"controller.anchor.P_s_N_per_m_s", "slip gain of eq. 12, N/(m s) (the paper: 5e6; docs/controllers.md)"},
    {"controller.anchor.P_N_per_s", "normal-force gain of eq. 12, 1/s"},
    {"controller.anchor.eps_slip_m", "slip below this counts as none (eq. 12), m"},
    {"controller.anchor.N_set_N", "the normal force an anchor is driven to, N (eq. 12)"},
    {"controller.anchor.onset_after_decrement", "eq. 13's 'F at onset' is taken after the decrement G"},
    {"controller.anchor.limit_jumps", "whether the per-tick limits also cap G's jumps"},
    {"controller.limits.max_N", "largest force B and C set, N"},
    {"controller.limits.min_N", "most compressive force B and C set, N"},
    {"controller.limits.max_rise_N", "largest rise of a force in one control tick, N"},
    {"controller.limits.max_drop_N", "largest drop of a force in one control tick, N"},
    {"controller.progress.R_N", "R of eq. 14, the progress mode's nominal force, N"},
    {"controller.progress.c1", "c1 of eq. 14, the first neighbours' weight"},
    {"controller.progress.c2", "c2 of eq. 14, the second neighbours' weight"},
    {"controller.progress.fbar", "eq. 14's rate: dwell (1 / a node's measured mean dwell) or cycle (the wave's)"},
    {"controller.progress.fbar_scale", "scales fbar"},
    {"controller.progress.jacobian_ratio", "eq. 14 with the segments' J ratios (false: ratio 1)"},
    {"controller.feedback.kappa", "C's feedback gain: eta = eps + kappa N^p (eq. 16)"},
    {"controller.feedback.p", "C's feedback power p (eq. 16)"},
    {"controller.gait_follower.file", "gait_follower: the gait.csv (or gait.json) of wormtune gait; relative to the file that names it; D starts on the gait"},
    {"controller.gait_follower.length_gain_N_per_m", "gait_follower: free segments' force per metre of length error"},
    {"controller.gait_follower.rate_gain_N_s_per_m", "gait_follower: free segments' force per m/s of length-rate error"},
    {"controller.gait_follower.normal_gain_per_s", "gait_follower: anchors' dF/dt per newton of normal-force error (< 1/sim.control_dt_s)"},
    {"controller.gait_follower.slip_gain_N_per_m", "gait_follower: anchors' force per metre of slip in a period"},
    {"controller.gait_follower.friction_margin", "gait_follower: anchors press so that the gait's traction uses at most this share of mu N"},
    {"controller.gait_follower.mu_static_estimate", "gait_follower: the friction coefficient D assumes"},
    {"controller.gait_follower.steep_slope", "gait_follower: an anchor on a wall steeper than this x mu only keeps contact"},
    {"controller.gait_follower.touch_normal_N", "gait_follower: a mean normal force above this is a touch-down, N"},
    {"controller.gait_follower.search_speed_mps", "gait_follower: a late segment shortens at this rate to find the wall, m/s"},
    {"controller.gait_follower.search_floor_m", "gait_follower: ... but no shorter than this, m (< 2 l0)"},
    {"controller.gait_follower.max_wait_s", "gait_follower: the clock waits at most this long for a late touch-down, s"},
    {"controller.gait_follower.closure", "gait_follower: free lengths between two anchors sum to their distance"},
    {"controller.gait_follower.max_rate_scale", "gait_follower: the clock may run this much faster where the stride shrinks (1: never)"},
    {"controller.playback.file", "playback: a CSV of one period of forces, header t_s,F1_N,...,Fn_N; relative "
                                 "to the file that names it"},
    {"controller.playback.period_s", "playback: the table's period, s"},
    {"controller.playback.start_file", "playback: a one-row CSV of the body's state at t = 0 instead of rest"},
    {"sim.duration_s", "simulated time, s, rounded up to whole control periods"},
    {"sim.dt_max_s", "largest body step, s; must divide sim.control_dt_s"},
    {"sim.dt_min_s", "a step that does not converge is halved down to this, s; below it the run fails"},
    {"sim.control_dt_s", "the controllers' period, s: forces are held between ticks"},
    {"sim.event_dt_s", "steps in which a contact changes mode are retried down to this, s (= dt_max_s: off; "
                       "unless set it follows sim.dt_max_s)"},
    {"sim.stop_at_pipe_end", "stop when the head leaves the pipe's far end (or a backward worm its entrance)"},
    {"output.dir", "where the result files go (--out overrides)"},
    {"output.every_s", "time-series interval, s, rounded to whole control periods"},
};

// The comment of one key: its meaning, then the values it allows.
std::string comment(const std::string& key, const std::string& allowed) {
  const auto it = kMeaning.find(key);
  if (it == kMeaning.end()) throw std::logic_error("config --defaults: no meaning written for " + key);
  return it->second + "; " + allowed;
}

// The lines of every section of Config{}, each with the dotted key it sets (from the indentation).
struct YamlLine {
  std::string key, text, value;
};
std::vector<YamlLine> default_lines() {
  std::vector<YamlLine> lines;
  std::istringstream in(to_yaml_every_section(Config{}));
  std::vector<std::string> path;
  for (std::string line; std::getline(in, line);) {
    const std::size_t indent = line.find_first_not_of(' ') / 2;
    const std::size_t colon = line.find(':');
    path.resize(indent);
    path.push_back(line.substr(indent * 2, colon - indent * 2));
    std::string key;
    for (const std::string& part : path) key += (key.empty() ? "" : ".") + part;
    lines.push_back({key, line, colon + 1 < line.size() ? line.substr(colon + 2) : ""});
  }
  return lines;
}

// Every section of Config{} with each key's comment after it.
std::string defaults_yaml() {
  std::map<std::string, std::string> allowed;
  for (const auto& [key, what] : config_allowed_values()) allowed[key] = what;
  std::ostringstream out;
  out << "# wormtune " << WORMTUNE_VERSION << ": the default config, every key with its default (the paper's\n"
      << "# values), what it means and the values it allows. A config file holds only the keys it\n"
      << "# changes; the others keep these values. docs/configuration.md has the same as a table.\n";
  for (const YamlLine& line : default_lines()) {
    const auto a = allowed.find(line.key);
    out << line.text << (a == allowed.end() ? "" : "   # " + comment(line.key, a->second)) << "\n";
  }
  return out.str();
}

// The reference table of docs/configuration.md: key, default, allowed values, meaning.
std::string defaults_markdown() {
  std::map<std::string, std::string> value;
  for (const YamlLine& line : default_lines()) value[line.key] = line.value.empty() ? "\"\"" : line.value;
  std::ostringstream out;
  out << "| key | default | allowed | meaning and unit |\n| --- | --- | --- | --- |\n";
  for (const auto& [key, what] : config_allowed_values()) {
    const auto it = kMeaning.find(key);
    if (it == kMeaning.end()) throw std::logic_error("config --defaults: no meaning written for " + key);
    out << "| `" << key << "` | `" << value[key] << "` | " << what << " | " << it->second << " |\n";
  }
  return out.str();
}

}  // namespace

Command add_config_command(CLI::App& app) {
  auto* sub = app.add_subcommand("config", "print the default config, every key with its comment");
  auto markdown = std::make_shared<bool>(false);
  auto defaults = std::make_shared<bool>(false);
  sub->add_flag("--defaults", *defaults, "the full default config as YAML, each key with its comment (meaning, "
                                         "unit, allowed values)")
      ->required();
  sub->add_flag("--markdown", *markdown, "the same as a Markdown table (docs/configuration.md holds it)");
  sub->footer("Example: wormtune config --defaults > my.yaml, then edit the keys to change and\n"
              "delete the rest.\n\nExit codes: 0 printed; 2 bad arguments.");
  return {sub, [markdown, defaults] {  // both alive while CLI11 parses into them
            std::cout << (*markdown ? defaults_markdown() : defaults_yaml());
            return static_cast<int>(kExitOk);
          }};
}

}  // namespace wormtune::cli
