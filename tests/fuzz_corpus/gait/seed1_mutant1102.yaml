name: ci_gait_small
model:
  body:
    segments: 6
schedule: {}
knots: 20
frequency:
  Hz: 1000.0
objective: max_speed
replay:
  periods: 1
ipopt:
  max_iterations: 3
