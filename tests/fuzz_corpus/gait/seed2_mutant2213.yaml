name: gait_paper_min_work_C_speed_margins
pipe_radius_m: 0.038
schedule:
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
  normal_min_N: .inf
frequency:
  Hz: 0.95
  free: true
  min_Hz: 0.2
  max_Hz: 5
objective: min_positive_work
speed_mps: 0.159
replay:
  periods: 1
ipopt:
  max_iterations: 3
