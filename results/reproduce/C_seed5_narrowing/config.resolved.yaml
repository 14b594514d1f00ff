seed: 5
body:
  segments: 12
  node_mass_kg: 0.1
  link_length_m: 0.04
  spring_K_N: 13
  torsion_k_Nm_per_rad: 1
  damping_Ns_per_m: 0.1
  initial_length_m: 0.04
  start_m: 4.0e-07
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
  type: shc_feedback
  sine:
    ramp_s: 2
  shc:
    alpha_per_s: 200
    gamma: 3
    zeta: 0.025
    eps: 1.0e-12
    threshold: 0.9
    waves: 2
  anchor:
    G_max_N: 20
    P_s_N_per_m_s: 5.0e+05
    P_N_per_s: 10
    eps_slip_m: 1.0e-06
    N_set_N: 15
    onset_after_decrement: true
    limit_jumps: false
  limits:
    max_N: 50
    min_N: -80
    max_rise_N: 10
    max_drop_N: 5
  progress:
    R_N: 100
    c1: 0.6
    c2: 0.4
    fbar: dwell
    fbar_scale: 1
    jacobian_ratio: false
  feedback:
    kappa: 3.0e-06
    p: 1.5
sim:
  duration_s: 14
  dt_max_s: 0.001
  dt_min_s: 1.0e-07
  control_dt_s: 0.001
  event_dt_s: 0.001
  stop_at_pipe_end: true
output:
  dir: results/reproduce/C_seed5_narrowing
  every_s: 0.01
