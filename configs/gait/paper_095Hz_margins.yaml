# As paper_095Hz.yaml with margins (80% of mu_s N, N >= 5 N): the fastest no-slip gait
# at controller A's and C's 0.95 Hz, one anchor per wave, 60 knots.
pipe_radius_m: 0.038
schedule: {per_wave: 6, anchors: 1, overlap: 1}
knots: 60
bounds: {length_min_m: 0.010, length_max_m: 0.070, force_min_N: -80, force_max_N: 50}
margins: {friction_fraction: 0.8, normal_min_N: 5}
frequency: {Hz: 0.95}
objective: max_speed
# The kinematic start, two perturbations of it and a cycle of controller A: gait.json
# lists each one's optimum and their spread.
starts: {perturbed: 2, controller_A: true}
replay: {periods: 5}
