# Controller A (sine wave, eq. 6) in a straight pipe: the paper's baseline run.
# SI units throughout; each key's unit is in its name. Keys left out keep their defaults
# (lib/wormtune/config.h); `wormtune` rejects unknown keys.

seed: 1

# The worm: n rhombus segments (n + 1 nodes) joined by torsion springs.
body:
  segments: 12
  node_mass_kg: 0.1
  link_length_m: 0.04          # l0, also every segment's rest length
  spring_K_N: 13.0             # K of the tangent spring S(l)
  torsion_k_Nm_per_rad: 1.0
  damping_Ns_per_m: 0.1        # a small damper (docs/physics.md, "Damping"); 0 is the paper's undamped body
  initial_length_m: 0.04       # start at rest
  start_m: 0.0                 # tail node position at t = 0

# Coulomb friction at the wall (isotropic: mu_kinetic_backward < 0).
friction:
  mu_static: 0.12
  mu_kinetic: 0.10
  mu_kinetic_backward: -1.0

# A straight 38 mm pipe, 1.6 m long; the run ends when the head leaves it.
pipe:
  preset: straight
  length_m: 1.6
  radius_m: 0.038

# How a new contact starts: the paper's slide-speed rule.
contact:
  new_contact_rule: paper
  new_contact_slide_speed_mps: 0.004

# Controller A: F_i = min(clip_N, A sin(2 pi (f t + waves i / n)) + b), the paper's values.
controller:
  type: sine
  sine:
    amplitude_N: 70.0          # A
    offset_N: 7.5              # b
    clip_N: 50.0
    frequency_Hz: 0.95
    waves: 2.0                 # waves along the body
    ramp_s: 2.0                # amplitude and offset rise over the first 2 s
    ramp_offset: true

# Time: 14 s simulated in body steps of at most 1 ms; the controller acts every 1 ms.
sim:
  duration_s: 14.0
  dt_max_s: 0.001
  dt_min_s: 1.0e-7
  control_dt_s: 0.001
  event_dt_s: 0.001            # = dt_max_s: event localisation off
  stop_at_pipe_end: true

# Results: summary and time series every 10 ms.
output:
  dir: results/paper_sine_straight
  every_s: 0.01
