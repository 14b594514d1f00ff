# A small tuning job for the test suite (seconds): controller A's amplitude and frequency
# on a 6-segment worm in a short straight pipe and a short narrowing.
base:
  body: {segments: 6}
  pipe: {length_m: 0.6}
  controller:
    type: sine
    sine: {ramp_s: 0.5}
  sim: {duration_s: 4.0}
parameters:
  - {key: controller.sine.amplitude_N, lower: 30, upper: 110}
  - {key: controller.sine.frequency_Hz, lower: 0.4, upper: 2.0, scale: log, start: 0.95}
scenarios:
  - name: straight
  - name: narrowing
    set:
      pipe:
        narrowings: [{start_m: 0.25, length_m: 0.15, min_radius_m: 0.035}]
objective: slip_loss_per_m
constraints: {min_speed_mps: 0.02}
algorithm: {name: GN_DIRECT_L}
stop: {evaluations: 30}
robustness:
  scenarios:
    - name: high_friction
      set: {friction: {mu_static: 0.144, mu_kinetic: 0.12}}
