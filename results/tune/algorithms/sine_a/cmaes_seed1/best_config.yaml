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
  preset: paper_narrowing
  length_m: 1.6
  radius_m: 0.038
  narrowings: [{start_m: 0.7, length_m: 0.316, min_radius_m: 0.027}]
  table: []
contact:
  new_contact_rule: paper
  new_contact_slide_speed_mps: 0.004
controller:
  type: sine
  sine:
    amplitude_N: 36.04470236309443
    offset_N: 28.77008332606426
    clip_N: 41.682973952495715
    frequency_Hz: 2.463563930701839
    waves: 2
    ramp_s: 2
    ramp_offset: true
sim:
  duration_s: 14
  dt_max_s: 0.001
  dt_min_s: 1.0e-07
  control_dt_s: 0.001
  event_dt_s: 0.001
  stop_at_pipe_end: true
output:
  dir: results/tune/algorithms/sine_a/cmaes_seed1/best_run
  every_s: 0.01
