# Drawn by `wormtune tune` (scenario pipes, seed 7, the tuning runs) at the job's start: wormtune simulate runs it
seed: 7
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
  mu_static: 0.0985260302059316
  mu_kinetic: 0.09850944856935993
  mu_kinetic_backward: -1
pipe:
  preset: straight
  length_m: 1.8290138045507767
  radius_m: 0.038
  narrowings: [{start_m: 0.7508115623161818, length_m: 0.15483659255033816, min_radius_m: 0.031993811695157574}, {start_m: 1.0335571060108206, length_m: 0.16786260912779644, min_radius_m: 0.026345497170916797}]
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
    file: ../gait.csv
    length_gain_N_per_m: 13.491669029495492
    rate_gain_N_s_per_m: 22.29819628728668
    normal_gain_per_s: 103.72552084851436
    slip_gain_N_per_m: 424.06085409627406
    friction_margin: 0.622117594581341
    mu_static_estimate: 0.12
    steep_slope: 0.027061505610442044
    touch_normal_N: 0.13004983690780936
    search_speed_mps: 0.19826625502475112
    search_floor_m: 0.012
    max_wait_s: 0.19643779924671423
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
  dir: results/tune/heldout/gait_follower/draws/pipes_seed7
  every_s: 0.01
