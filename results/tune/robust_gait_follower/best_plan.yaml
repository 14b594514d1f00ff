# Written by `wormtune tune`: the job's start against its best, in every scenario's pipe.
# Run it with: wormtune reproduce best_plan.yaml --out DIR
base:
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
      file: gait.csv
      length_gain_N_per_m: 50
      rate_gain_N_s_per_m: 25
      normal_gain_per_s: 80
      slip_gain_N_per_m: 0
      friction_margin: 0.7
      mu_static_estimate: 0.12
      steep_slope: 0.05
      touch_normal_N: 0.5
      search_speed_mps: 0.4
      search_floor_m: 0.012
      max_wait_s: 0.15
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
    every_s: 0.01
seeds: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16]
start_offset_m: 0
runs:
  - name: start
    label: the tuning job's start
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
        file: gait.csv
        length_gain_N_per_m: 50
        rate_gain_N_s_per_m: 25
        normal_gain_per_s: 80
        slip_gain_N_per_m: 0
        friction_margin: 0.7
        mu_static_estimate: 0.12
        steep_slope: 0.05
        touch_normal_N: 0.5
        search_speed_mps: 0.4
        search_floor_m: 0.012
        max_wait_s: 0.15
        closure: false
        max_rate_scale: 1.1
    pipes:
      - straight
  - name: best
    label: the tuning job's best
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
        file: gait.csv
        length_gain_N_per_m: 38.59468112272138
        rate_gain_N_s_per_m: 22.208562168335245
        normal_gain_per_s: 80.97581090517515
        slip_gain_N_per_m: 228.66209355429442
        friction_margin: 0.6867318949182681
        mu_static_estimate: 0.12
        steep_slope: 0.02956313452115063
        touch_normal_N: 1.6097746451068569
        search_speed_mps: 0.35362960385347736
        search_floor_m: 0.012
        max_wait_s: 0.11123747786379513
        closure: false
        max_rate_scale: 1.1
    pipes:
      - straight
