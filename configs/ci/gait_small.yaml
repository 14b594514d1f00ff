# A small max-speed gait for CI (seconds): 6 segments, 2 waves of 3, one anchor, 20 knots.
model:
  body: {segments: 6}
schedule: {per_wave: 3, anchors: 1}
knots: 20
frequency: {Hz: 1.0}
objective: max_speed
# The kinematic start, two perturbations of it and a cycle of controller A: gait.json
# lists each one's optimum and their spread.
starts: {perturbed: 2, controller_A: true}
replay: {periods: 5}
