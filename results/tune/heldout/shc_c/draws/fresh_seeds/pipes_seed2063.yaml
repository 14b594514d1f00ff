# Drawn by `wormtune tune` (scenario pipes, seed 2063, the fresh_seeds runs) at the job's start: wormtune simulate runs it
seed: 2063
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
  mu_static: 0.11148718789970724
  mu_kinetic: 0.1079225932211834
  mu_kinetic_backward: -1
pipe:
  preset: straight
  length_m: 2.2465282849785204
  radius_m: 0.038
  narrowings: [{start_m: 0.6485927353131024, length_m: 0.20832791699936692, min_radius_m: 0.041226984373124755}, {start_m: 0.9150547624114016, length_m: 0.23370039964250508, min_radius_m: 0.02521513593754539}, {start_m: 1.2087298025224353, length_m: 0.2201137057693096, min_radius_m: 0.04135809526979541}, {start_m: 1.5480341180701769, length_m: 0.19238102293704612, min_radius_m: 0.029684426590472438}]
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
  dir: results/tune/heldout/shc_c/draws/fresh_seeds/pipes_seed2063
  every_s: 0.01
