# A small tuning job for the test suite (seconds): controller C's network and anchoring
# gains on a 6-segment worm (one wave) in a short pipe with a narrowing, over two seeds.
base:
  body: {segments: 6}
  pipe:
    length_m: 0.6
    narrowings: [{start_m: 0.25, length_m: 0.15, min_radius_m: 0.035}]
  controller:
    type: shc_feedback
    shc: {waves: 1}
  sim: {duration_s: 4.0}
parameters:
  - {key: controller.shc.gamma, lower: 1.5, upper: 6.0, scale: log}
  - {key: controller.anchor.G_max_N, lower: 5, upper: 40}
  - {key: controller.feedback.kappa, lower: 1.0e-7, upper: 1.0e-4, scale: log}
seeds: [1, 2]
objective:
  terms: [{metric: slip_loss_per_m, weight: 1}]
  over_scenarios: mean
constraints:
  min_speed_mps: 0.02
  shc_screen: {interval_min_s: 0.01, interval_max_s: 2.0}
algorithm: {name: GN_CRS2_LM, seed: 3}
stop: {evaluations: 20}
robustness:
  seeds: [11, 12]
