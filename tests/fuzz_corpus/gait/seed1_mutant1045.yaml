name: ci_gait_small
model:
  body:
    segments: 6
schedule:
  per_wave: 3
  anchors: 1
knots: 20
frequency:
  Hz: 1.0e-06
objective: max_speed
replay:
  periods: 1
ipopt:
  max_iterations: 3
