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
    type: sine
    sine:
      amplitude_N: 70
      offset_N: 7.5
      clip_N: 50
      frequency_Hz: 0.95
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
    every_s: 0.01
seeds: [1, 2, 3, 4, 5]
start_offset_m: 9.9999999999999995e-08
runs:
  - name: start
    label: the tuning job's start
    controller:
      type: sine
      sine:
        amplitude_N: 70
        offset_N: 7.5
        clip_N: 50
        frequency_Hz: 0.95
        waves: 2
        ramp_s: 2
        ramp_offset: true
    pipes:
      - paper_narrowing
      - straight
      - name: shallow
        preset: paper_narrowing
        length_m: 1.6
        radius_m: 0.038
        narrowings: [{start_m: 0.7, length_m: 0.316, min_radius_m: 0.031}]
        table: []
      - name: deep_long
        preset: paper_narrowing
        length_m: 1.6
        radius_m: 0.038
        narrowings: [{start_m: 0.6, length_m: 0.5, min_radius_m: 0.025}]
        table: []
  - name: best
    label: the tuning job's best
    controller:
      type: sine
      sine:
        amplitude_N: 37.08204736417798
        offset_N: 30
        clip_N: 80
        frequency_Hz: 2.50695306913024
        waves: 2
        ramp_s: 2
        ramp_offset: true
    pipes:
      - paper_narrowing
      - straight
      - name: shallow
        preset: paper_narrowing
        length_m: 1.6
        radius_m: 0.038
        narrowings: [{start_m: 0.7, length_m: 0.316, min_radius_m: 0.031}]
        table: []
      - name: deep_long
        preset: paper_narrowing
        length_m: 1.6
        radius_m: 0.038
        narrowings: [{start_m: 0.6, length_m: 0.5, min_radius_m: 0.025}]
        table: []
