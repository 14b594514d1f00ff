# The paper's worm in the 38 mm pipe: the no-slip gait of least integral of sum F^2 dt per
# metre at controller C's straight-pipe speed (0.159 m/s, results/reproduce), frequency free.
pipe_radius_m: 0.038
schedule: {per_wave: 6, anchors: 1, overlap: 1}
knots: 60
bounds: {length_min_m: 0.010, length_max_m: 0.070, force_min_N: -80, force_max_N: 50}
frequency: {Hz: 0.95, free: true, min_Hz: 0.2, max_Hz: 5}
objective: min_force_squared
speed_mps: 0.159
# The kinematic start, one perturbation of it and a cycle of controller A (an effort
# optimum is local: gait.json lists each start's optimum and their spread).
starts: {perturbed: 1, controller_A: true}
replay: {periods: 5}
