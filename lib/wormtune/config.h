// The run configuration: every parameter a run depends on, in SI units with the unit
// in the name. Plain structs with their defaults (the paper's values); config_yaml.h maps
// them to and from YAML and validates them. A Config is read once and never mutated by a
// run.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace wormtune {

struct BodyConfig {
  int segments = 12;                   // n >= 3 rhombus segments, n+1 nodes
  double node_mass_kg = 0.1;           // m, every node
  double link_length_m = 0.040;        // l0: rhombus link length = rest length
  double spring_K_N = 13.0;            // K of S(l) = K tan(pi/2 (l - l0)/l0)
  double torsion_k_Nm_per_rad = 1.0;   // k between adjacent rhombi
  double damping_Ns_per_m = 0.1;       // c: viscous damper on dl/dt of each segment (docs/physics.md, "Damping")
  double initial_length_m = 0.040;     // every segment's length at t = 0 (at rest)
  double start_m = 0.0;                // tail node position at t = 0
};

// Coulomb friction, per wall. Backward/forward refer to the direction the contact point
// slides; isotropic friction has equal coefficients.
struct FrictionConfig {
  double mu_static = 0.12;
  double mu_kinetic = 0.10;
  double mu_kinetic_backward = -1.0;   // < 0: same as mu_kinetic (isotropic)
};

struct Narrowing {                     // raised-cosine change of radius on [start, start+length]
  double start_m = 0.7;
  double length_m = 0.316;
  double min_radius_m = 0.027;         // extreme radius; larger than radius_m makes a widening
};

struct PipeConfig {
  std::string preset = "straight";     // "straight" or "paper_narrowing" (1.6 m, 38 -> 27 mm)
  double length_m = 1.6;               // the run stops when the head node leaves the pipe
  double radius_m = 0.038;             // base radius
  std::vector<Narrowing> narrowings;   // applied on top of the base radius
  std::vector<std::array<double, 2>> table;  // [x_m, r_m] piecewise linear; replaces the above
};

// How contacts are resolved (docs/model.md section 2).
struct ContactConfig {
  // "paper": a new contact slides in its direction of motion if its contact point moves
  // faster than new_contact_slide_speed_mps, else sticks. "complementarity": a new contact
  // takes its state from the Coulomb solution with mu_kinetic.
  std::string new_contact_rule = "paper";
  double new_contact_slide_speed_mps = 0.004;  // the paper's 1e-4 l0 per 1 ms step
};

struct SineConfig {                    // controller A, eq. 6
  double amplitude_N = 70.0;
  double offset_N = 7.5;
  double clip_N = 50.0;
  double frequency_Hz = 0.95;
  double waves = 2.0;                  // waves per body; negative reverses the wave
  double ramp_s = 2.0;                 // amplitude (and offset) rise linearly over this time
  bool ramp_offset = true;             // whether the offset ramps with the amplitude
  bool operator==(const SineConfig&) const = default;
};

struct ShcConfig {                     // the SHC network, eqs. 7-9
  double alpha_per_s = 200.0;          // growth rate
  double gamma = 3.0;                  // inhibition of the near neighbours
  double zeta = 0.025;                 // weak inhibition just short of the next wave
  double eps = 1e-12;                  // baseline noise magnitude
  double threshold = 0.9;              // a node is active above this
  int waves = 2;                       // waves along the body; >= 4 segments per wave
  bool operator==(const ShcConfig&) const = default;
};

struct AnchorConfig {                  // anchor mode, eqs. 10-13
  double G_max_N = 20.0;               // onset decrement, 0 at the tail rising to this at the head
  double P_s_N_per_m_s = 5e5;          // slip gain (the paper: 5e6; see docs/controllers.md)
  double P_N_per_s = 10.0;             // normal-force gain
  double eps_slip_m = 1e-6;            // slip below this counts as none
  double N_set_N = 15.0;               // normal-force set point
  bool onset_after_decrement = true;   // eq. 13's "F at onset" is taken after the decrement
  bool limit_jumps = false;            // whether the per-step change limits cap the G jumps
  bool operator==(const AnchorConfig&) const = default;
};

struct ForceLimitConfig {              // bounds on the SHC controllers' forces
  double max_N = 50.0;
  double min_N = -80.0;
  double max_rise_N = 10.0;            // largest increase per control step
  double max_drop_N = 5.0;             // largest decrease per control step
  bool operator==(const ForceLimitConfig&) const = default;
};

struct ProgressConfig {                // progress mode, eq. 14
  double R_N = 100.0;                  // nominal force range
  double c1 = 0.6;                     // first-neighbour weight
  double c2 = 0.4;                     // second-neighbour weight
  std::string fbar = "dwell";          // "dwell": 1/(mean dwell of one node); "cycle": 1/cycle
  double fbar_scale = 1.0;             // multiplies fbar
  bool jacobian_ratio = false;         // use the J ratios of eq. 14 instead of 1
  bool operator==(const ProgressConfig&) const = default;
};

struct FeedbackConfig {                // controller C, eq. 16: eta = eps + kappa N^p
  double kappa = 3e-6;
  double p = 1.5;
  bool operator==(const FeedbackConfig&) const = default;
};

// Open-loop playback of a periodic force table (the replays of `wormtune gait`). The files
// are CSV (playback_table.h); a relative path is relative to the config file's directory.
// Loading a config reads them into `forces` and `start` and keeps their paths absolute.
struct PlaybackConfig {
  std::string file;                    // the force table: t_s, F1_N..Fn_N over one period
  double period_s = 1.0;               // the table's period: row r is the force at r period_s / rows
  std::string start_file;              // the body's state at t = 0; "": at rest, as body.* place it
  std::vector<std::vector<double>> forces;  // from `file`: n forces per row, interpolated linearly
  std::vector<double> start;           // from `start_file`: x[n+1], v[n+1], mode[n], anchor[n], N[n], T[n]
  bool operator==(const PlaybackConfig&) const = default;
};

// A gait that `wormtune gait` wrote (gait.csv), as controller D's reference: one period on a
// uniform grid, read by gait_table.h. Rows are samples at t = r period_s / rows.
struct GaitReference {
  double period_s = 0;
  std::vector<double> t_s;                                                      // [row], as read
  std::vector<std::vector<double>> length_m, force_N, normal_N, tangential_N;  // [row][segment]
  std::vector<std::vector<double>> x_m;                                         // [row][node]
  std::vector<std::vector<char>> contact;                                       // [row][segment]
  std::vector<double> start;           // the state at row 0, laid out as PlaybackConfig::start
  bool operator==(const GaitReference&) const = default;
};

// Controller D (gait_follower.h): the gait's lengths tracked with its forces as feedforward,
// anchors started by sensed contact and mapped to the sensed contact length, their normal
// force regulated to the traction they carry, and the wave held together by one clock.
struct GaitFollowerConfig {
  std::string file;                    // gait.csv (or the gait.json beside it); relative: to the config
  double length_gain_N_per_m = 50.0;   // free segments: force per metre of length error
  double rate_gain_N_s_per_m = 25.0;   // free segments: force per m/s of length-rate error
  double normal_gain_per_s = 80.0;     // anchors: dF/dt per newton of normal-force error
  double slip_gain_N_per_m = 0.0;      // anchors: force per metre of slip in a control period
  double friction_margin = 0.7;        // anchors press so that |T| <= margin mu N
  double mu_static_estimate = 0.12;    // the friction coefficient the controller assumes
  double steep_slope = 0.05;           // an anchor on a wall steeper than this x mu only keeps contact
  double touch_normal_N = 0.5;         // a mean normal force above this is a touch-down
  double search_speed_mps = 0.4;       // a late segment shortens at this rate to find the wall
  double search_floor_m = 0.012;       // ... down to this length
  double max_wait_s = 0.15;            // the wave waits at most this long for a late touch-down
  bool closure = false;                // free lengths between two anchors sum to their distance
  double max_rate_scale = 1.1;         // the clock may run up to this much faster in narrow pipes
  GaitReference gait;                  // from `file`
  bool operator==(const GaitFollowerConfig&) const = default;
};

struct ControllerConfig {
  std::string type = "sine";           // "sine" (A), "shc" (B), "shc_feedback" (C), "playback",
                                       // "gait_follower" (D)
  SineConfig sine;
  ShcConfig shc;
  AnchorConfig anchor;
  ForceLimitConfig limits;
  ProgressConfig progress;
  FeedbackConfig feedback;
  PlaybackConfig playback;
  GaitFollowerConfig gait_follower;
};

struct SimConfig {
  double duration_s = 14.0;
  double dt_max_s = 1e-3;              // largest body step; must divide control_dt_s
  double dt_min_s = 1e-7;              // below this an unconverged step fails the run
  double control_dt_s = 1e-3;          // controller period (forces held in between)
  double event_dt_s = 1e-3;            // contact events are localised to this step (= dt_max: off);
                                       // a config file without it follows dt_max_s
  bool stop_at_pipe_end = true;        // stop when the head leaves the pipe's far end, or the
                                       // whole body has crawled backward out of its entrance
                                       // (the head back before x = 0, once it has been in)
};

struct OutputConfig {
  std::string dir = "results/run";
  double every_s = 0.01;               // time-series interval
};

struct Config {
  std::uint64_t seed = 1;
  BodyConfig body;
  FrictionConfig friction;
  PipeConfig pipe;
  ContactConfig contact;
  ControllerConfig controller;
  SimConfig sim;
  OutputConfig output;
};

}  // namespace wormtune
