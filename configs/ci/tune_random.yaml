# A small robust tuning job for the test suite (seconds): controller A's amplitude and
# frequency on a 6-segment worm, over four pipes drawn from a distribution (0-2 narrowings,
# 0-1 widening, a 0.7-0.9 m pipe, friction and body +-20% and +-10%), scored by the CVaR
# of the slip loss per metre over the worst half of the runs, at least 3 of 4 runs passing.
base:
  body: {segments: 6}
  pipe: {length_m: 0.8}
  controller:
    type: sine
    sine: {ramp_s: 0.5}
  sim: {duration_s: 6.0}
parameters:
  - {key: controller.sine.amplitude_N, lower: 30, upper: 110}
  - {key: controller.sine.frequency_Hz, lower: 0.4, upper: 2.0, scale: log, start: 0.95}
scenarios:
  - name: drawn
    random:
      length_m: [0.7, 0.9]
      narrowings: {count: [0, 2], length_m: [0.06, 0.1], radius_m: [0.033, 0.036]}
      widenings: {count: [0, 1], length_m: [0.06, 0.1], radius_m: [0.040, 0.042]}
      features_from_m: 0.25
      mu_static: [0.096, 0.144]
      mu_kinetic: [0.08, 0.12]
      node_mass: 0.1
      spring_K: 0.1
seeds: [1, 2, 3, 4]
objective: {metric: slip_loss_per_m, aggregate: cvar, alpha: 0.5}
constraints: {min_speed_mps: 0.02, min_pass_rate: 0.75}
algorithm: {name: GN_DIRECT_L}
stop: {evaluations: 16}
robustness:
  seeds: [11, 12, 13, 14]
  finer_step: false
