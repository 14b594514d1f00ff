# Tuning controller B (SHC without feedback): the network's inhibitions and the anchoring
# gains, for the least slip loss per metre of travel
# over four pipes, subject to passing every narrowing (a run that does not pass fails and
# ranks below every success) and a mean speed of at least 0.1 m/s.
#   wormtune tune configs/tune/shc_b.yaml --jobs 2        (results/tune/shc_b/)
# shc_c.yaml and sine_a.yaml share its scenarios, seeds, objective, constraints, algorithm
# and budget, so the three tuned controllers compare fairly (docs/tuning.md).
base:
  controller: {type: shc}            # every other key: the paper's values (config.h)
parameters:
  - {key: controller.shc.gamma, lower: 1.5, upper: 6.0, scale: log}
  - {key: controller.shc.zeta, lower: 0.005, upper: 0.2, scale: log}
  - {key: controller.anchor.G_max_N, lower: 0, upper: 50}
  - {key: controller.anchor.P_s_N_per_m_s, lower: 1.0e+4, upper: 1.0e+7, scale: log}
  - {key: controller.anchor.P_N_per_s, lower: 0.5, upper: 100, scale: log}
  - {key: controller.anchor.N_set_N, lower: 2, upper: 40}
scenarios:
  - name: narrowing               # the paper's pipe: 38 -> 27 mm over 0.7..1.016 m
    set: {pipe: {preset: paper_narrowing}}
  - name: straight                # 38 mm throughout
    set: {pipe: {preset: straight}}
  - name: shallow                 # 38 -> 31 mm, where the paper's narrows
    set: {pipe: {preset: paper_narrowing, narrowings: [{start_m: 0.7, length_m: 0.316, min_radius_m: 0.031}]}}
  - name: deep_long               # 38 -> 25 mm over half a metre
    set: {pipe: {preset: paper_narrowing, narrowings: [{start_m: 0.6, length_m: 0.5, min_radius_m: 0.025}]}}
# B and C vary by about +-10% between noise seeds: five seeds per scenario, the same at every
# point (common random numbers); the k-th seed's runs start k x 0.1 um further along, which
# gives the deterministic sine (sine_a.yaml) the same number of runs and a spread too.
seeds: [1, 2, 3, 4, 5]
start_offset_m: 1.0e-7
objective:
  terms: [{metric: slip_loss_per_m, weight: 1}]
  over_scenarios: mean
constraints:
  min_speed_mps: 0.1
  # No simulation for a network without a heteroclinic cycle or with a predicted onset
  # interval (shc-analyze: passage + transit, 0.163 s at the paper's gamma and zeta) outside
  # 0.03..0.6 s.
  shc_screen: {interval_min_s: 0.03, interval_max_s: 0.6}
# CMA-ES (pagmo2, its own lambda): on shc_c.yaml's objective it ended 10% below GN_ISRES at the
# same 300 points (docs/robust-tuning.md, "Choosing the default algorithm").
algorithm: {name: cmaes, seed: 1}
stop: {evaluations: 300}
polish: {algorithm: LN_COBYLA, evaluations: 60}
# The answer: the best of the search's 5 best points on 5 other seeds, so that the tuning
# seeds' luck does not choose it.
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
