# The paper's worm in the 38 mm pipe: the fastest no-slip gait with the frequency free in
# 0.2..50 Hz (the widest range a job takes): the body's own ceiling under the -80..50 N
# force bounds lies inside it (a 5 Hz bound bound the optimum).
pipe_radius_m: 0.038
schedule: {per_wave: 6, anchors: 1, overlap: 1}
knots: 60
bounds: {length_min_m: 0.010, length_max_m: 0.070, force_min_N: -80, force_max_N: 50}
frequency: {Hz: 0.95, free: true, min_Hz: 0.2, max_Hz: 50}
objective: max_speed
# The kinematic start, two perturbations of it and a cycle of controller A: gait.json
# lists each one's optimum and their spread.
starts: {perturbed: 2, controller_A: true}
replay: {periods: 5}
