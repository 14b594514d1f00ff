# Drawn by `wormtune tune` (scenario pipes, seed 2096, the fresh_seeds runs) at the job's start: wormtune simulate runs it
seed: 2096
body:
  segments: 12
  node_mass_kg: 0.1
  link_length_m: 0.04
  spring_K_N: 13
  torsion_k_Nm_per_rad: 1
  damping_Ns_per_m: 0.1
  initial_length_m: 0.04
  start_m: 0
friction:
  mu_static: 0.12002982340401704
  mu_kinetic: 0.0980270431495235
  mu_kinetic_backward: -1
pipe:
  preset: straight
  length_m: 1.9937684989936209
  radius_m: 0.038
  narrowings: [{start_m: 1.3090720315440474, length_m: 0.11166769929967663, min_radius_m: 0.0414520919139014}]
  table: []
contact:
  new_contact_rule: paper
  new_contact_slide_speed_mps: 0.004
controller:
  type: gait_follower
  sine:
    ramp_s: 2
  limits:
    max_N: 50
    min_N: -80
    max_rise_N: 10
    max_drop_N: 5
  gait_follower:
    file: ../../gait.csv
    length_gain_N_per_m: 112.51119760148245
    rate_gain_N_s_per_m: 24.778408287804005
    normal_gain_per_s: 126.82808032336541
    slip_gain_N_per_m: 608.5278123674859
    friction_margin: 0.5113354541043598
    mu_static_estimate: 0.12
    steep_slope: 0.0888112215072305
    touch_normal_N: 0.19958479289548076
    search_speed_mps: 0.3492646696944487
    search_floor_m: 0.012
    max_wait_s: 0.21977327041915823
    closure: false
    max_rate_scale: 1.1
sim:
  duration_s: 24
  dt_max_s: 0.001
  dt_min_s: 1.0e-07
  control_dt_s: 0.001
  event_dt_s: 0.001
  stop_at_pipe_end: true
output:
  dir: results/tune/heldout/gait_follower/draws/fresh_seeds/pipes_seed2096
  every_s: 0.01
