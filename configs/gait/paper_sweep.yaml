# The speed/effort Pareto front of the paper's worm in the 38 mm pipe: the least positive
# actuator work per metre at each required speed, frequency free.
pipe_radius_m: 0.038
schedule: {per_wave: 6, anchors: 1, overlap: 1}
knots: 60
bounds: {length_min_m: 0.010, length_max_m: 0.070, force_min_N: -80, force_max_N: 50}
frequency: {Hz: 0.95, free: true, min_Hz: 0.2, max_Hz: 5}
objective: min_positive_work
sweep: {speeds_mps: [0.05, 0.10, 0.159, 0.20, 0.30]}
replay: {periods: 5}
