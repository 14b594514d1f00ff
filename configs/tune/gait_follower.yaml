# Tuning controller D (gait_follower, docs/follower.md): its feedback gains, friction margin,
# touch threshold, search and wait, for the least slip loss per metre over the four tuning
# pipes of shc_c.yaml, subject to passing every narrowing and a mean speed of at least
# 0.137 m/s (80% of the gait's 171 mm/s).
#   wormtune tune configs/tune/gait_follower.yaml --jobs 2     (results/tune/gait_follower/)
# The scenarios, seeds, budget, validation and checks are shc_c.yaml's, so that D and tuned C
# compare fairly; robust_gait_follower.yaml tunes D over the robust distribution instead.
base:
  controller:
    type: gait_follower
    # relative to this file; the other keys hold their defaults
    gait_follower: {file: ../../results/gait/paper_095Hz_follower/gait.csv}
parameters:
  - {key: controller.gait_follower.length_gain_N_per_m, lower: 10, upper: 5000, scale: log}
  - {key: controller.gait_follower.rate_gain_N_s_per_m, lower: 0.5, upper: 50, scale: log}
  - {key: controller.gait_follower.normal_gain_per_s, lower: 1, upper: 500, scale: log}
  - {key: controller.gait_follower.slip_gain_N_per_m, lower: 0, upper: 2000}   # higher only adds slip
  - {key: controller.gait_follower.friction_margin, lower: 0.3, upper: 1.0}
  - {key: controller.gait_follower.steep_slope, lower: 0.02, upper: 1.5, scale: log}
  - {key: controller.gait_follower.touch_normal_N, lower: 0.1, upper: 10, scale: log}
  - {key: controller.gait_follower.search_speed_mps, lower: 0.02, upper: 0.5, scale: log}
  - {key: controller.gait_follower.max_wait_s, lower: 0, upper: 0.3}
scenarios:
  - name: narrowing               # the paper's pipe: 38 -> 27 mm over 0.7..1.016 m
    set: {pipe: {preset: paper_narrowing}}
  - name: straight                # 38 mm throughout
    set: {pipe: {preset: straight}}
  - name: shallow                 # 38 -> 31 mm, where the paper's narrows
    set: {pipe: {preset: paper_narrowing, narrowings: [{start_m: 0.7, length_m: 0.316, min_radius_m: 0.031}]}}
  - name: deep_long               # 38 -> 25 mm over half a metre
    set: {pipe: {preset: paper_narrowing, narrowings: [{start_m: 0.6, length_m: 0.5, min_radius_m: 0.025}]}}
# D is deterministic: the k-th seed's runs start k x 0.1 um further along, five
# realisations of each run, as for the sine in sine_a.yaml.
seeds: [1, 2, 3, 4, 5]
start_offset_m: 1.0e-7
objective:
  terms: [{metric: slip_loss_per_m, weight: 1}]
  over_scenarios: mean
constraints:
  min_speed_mps: 0.137
algorithm: {name: cmaes, seed: 1}
stop: {evaluations: 300}
polish: {algorithm: LN_COBYLA, evaluations: 60}
validation: {seeds: [201, 202, 203, 204, 205], top: 5}
robustness:
  seeds: [101, 102, 103, 104, 105]
  scenarios:
    - name: held_out_profile      # a pipe profile not tuned on: two narrowings, 38 -> 29 and 38 -> 30 mm
      set: {pipe: {preset: paper_narrowing, narrowings: [{start_m: 0.55, length_m: 0.25, min_radius_m: 0.029},
                                                         {start_m: 0.95, length_m: 0.3, min_radius_m: 0.030}]}}
    - name: friction_plus_20      # the paper's pipe with 20% more friction
      set: {pipe: {preset: paper_narrowing}, friction: {mu_static: 0.144, mu_kinetic: 0.12}}
  finer_step: true
