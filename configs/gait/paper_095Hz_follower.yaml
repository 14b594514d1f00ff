# Controller D's reference (docs/follower.md, "The reference gait's margins"): as
# paper_095Hz.yaml with wide margins (anchors use at most 40% of mu_s N and press with at
# least 10 N). At 0.95 Hz the stride bound, not friction, sets the speed, so this gait is as
# fast as paper_095Hz (171.1 mm/s), but its anchors need a third of the traction; D,
# following it, slips a third less in pipes the gait was not computed for.
pipe_radius_m: 0.038
schedule: {per_wave: 6, anchors: 1, overlap: 1}
knots: 60
bounds: {length_min_m: 0.010, length_max_m: 0.070, force_min_N: -80, force_max_N: 50}
margins: {friction_fraction: 0.4, normal_min_N: 10}
frequency: {Hz: 0.95}
objective: max_speed
# The kinematic start, two perturbations of it and a cycle of controller A: gait.json
# lists each one's optimum and their spread.
starts: {perturbed: 2, controller_A: true}
replay: {periods: 5}
