# Drawn by `wormtune tune` (scenario pipes, seed 2046, the fresh_seeds runs) at the job's start: wormtune simulate runs it
seed: 2046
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
  mu_static: 0.11465068945407662
  mu_kinetic: 0.11411797709574106
  mu_kinetic_backward: -1
pipe:
  preset: straight
  length_m: 1.987461582869074
  radius_m: 0.038
  narrowings: [{start_m: 0.6833192721899946, length_m: 0.18662212467622094, min_radius_m: 0.02727837851860753}, {start_m: 1.0624661952740602, length_m: 0.13153143786895605, min_radius_m: 0.03306397819519035}, {start_m: 1.2820259724328713, length_m: 0.10841469597129463, min_radius_m: 0.041010493460986244}]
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
    gamma: 2.368362183362913
    zeta: 0.027196296158642195
    eps: 1.0e-12
    threshold: 0.9
    waves: 2
  anchor:
    G_max_N: 6.336992863568194
    P_s_N_per_m_s: 23466.383637061637
    P_N_per_s: 78.12155358751838
    eps_slip_m: 1.0e-06
    N_set_N: 7.793179715147625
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
    kappa: 2.3704637179325676e-08
    p: 0.7937360577611592
sim:
  duration_s: 24
  dt_max_s: 0.001
  dt_min_s: 1.0e-07
  control_dt_s: 0.001
  event_dt_s: 0.001
  stop_at_pipe_end: true
output:
  dir: results/tune/heldout/shc_c/draws/fresh_seeds/pipes_seed2046
  every_s: 0.01
