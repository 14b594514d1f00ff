name: gait_paper_095Hz_margins
pipe_radius_m: 0.038
schedule:
  per_wave: 6
  anchors: 1
  overlap: 1
knots: 60
bounds:
  length_min_m: 0.01
  length_max_m: 0.07
  force_min_N: -80
  force_max_N: 50
margins:
  friction_fraction: 0.8
  normal_min_N: 5
frequency:
  Hz: 1.0e+308
objective: max_speed
replay:
  periods: 1
ipopt:
  max_iterations: 3
