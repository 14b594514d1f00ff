# Drawn by `wormtune tune` (scenario pipes, seed 2095, the fresh_seeds runs) at the job's start: wormtune simulate runs it
seed: 2095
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
  mu_static: 0.13396354074945085
  mu_kinetic: 0.1130093187237797
  mu_kinetic_backward: -1
pipe:
  preset: straight
  length_m: 2.3535126069088905
  radius_m: 0.038
  narrowings: [{start_m: 0.6022318353285236, length_m: 0.30599915860075744, min_radius_m: 0.026530528742002152}, {start_m: 1.074795469222612, length_m: 0.1825087596960368, min_radius_m: 0.027987180387208686}, {start_m: 1.4745574724396542, length_m: 0.2850179358947323, min_radius_m: 0.02613404952407279}]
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
  duration_s: 24
  dt_max_s: 0.001
  dt_min_s: 1.0e-07
  control_dt_s: 0.001
  event_dt_s: 0.001
  stop_at_pipe_end: true
output:
  dir: results/tune/robust_shc_c/draws/fresh_seeds/pipes_seed2095
  every_s: 0.01
