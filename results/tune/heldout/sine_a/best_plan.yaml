# Written by `wormtune tune`: the job's start against its best, in every scenario's pipe.
# Run it with: wormtune reproduce best_plan.yaml --out DIR
# Note: scenario pipes sets keys beyond its pipe; here it runs with the base's.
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
      amplitude_N: 36.58409787321279
      offset_N: 29.752671928314477
      clip_N: 45.956875738287714
      frequency_Hz: 2.45299987760414
      waves: 2
      ramp_s: 2
      ramp_offset: true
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
      type: sine
      sine:
        amplitude_N: 36.58409787321279
        offset_N: 29.752671928314477
        clip_N: 45.956875738287714
        frequency_Hz: 2.45299987760414
        waves: 2
        ramp_s: 2
        ramp_offset: true
    pipes:
      - straight
  - name: best
    label: the tuning job's best
    controller:
      type: sine
      sine:
        amplitude_N: 36.58409787321279
        offset_N: 29.752671928314477
        clip_N: 45.956875738287714
        frequency_Hz: 2.45299987760414
        waves: 2
        ramp_s: 2
        ramp_offset: true
    pipes:
      - straight
