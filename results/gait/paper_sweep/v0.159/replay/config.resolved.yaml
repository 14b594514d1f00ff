seed: 1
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
  mu_static: 0.12
  mu_kinetic: 0.1
  mu_kinetic_backward: -1
pipe:
  preset: straight
  length_m: 1.0e+06
  radius_m: 0.038
  narrowings: []
  table: []
contact:
  new_contact_rule: paper
  new_contact_slide_speed_mps: 0.004
controller:
  type: playback
  sine:
    ramp_s: 0.5311325722385201
  playback:
    file: playback_forces.csv
    period_s: 0.5311325722385201
    start_file: playback_start.csv
sim:
  duration_s: 2.6556628611926003
  dt_max_s: 0.001
  dt_min_s: 1.0e-07
  control_dt_s: 0.001
  event_dt_s: 0.001
  stop_at_pipe_end: false
output:
  dir: results/gait/paper_sweep/v0.159/replay
  every_s: 0.01
