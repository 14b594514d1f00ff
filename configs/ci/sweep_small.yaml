# A small sweep for the test suite (seconds): controller A's amplitude and frequency on a
# 6-segment worm in a short straight pipe, a 3 x 2 grid over two seeds.
base:
  body: {segments: 6}
  pipe: {length_m: 0.6}
  controller:
    type: sine
    sine: {ramp_s: 0.5}
  sim: {duration_s: 2.0}
parameters:
  - {key: controller.sine.amplitude_N, lower: 40, upper: 100}
  - {key: controller.sine.frequency_Hz, lower: 0.6, upper: 1.5, scale: log}
seeds: [1, 2]
start_offset_m: 1.0e-7
objective: slip_loss_per_m
design: {kind: grid, levels: [3, 2]}
