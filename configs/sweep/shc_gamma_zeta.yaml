# The SHC design map: controller C's network over its inhibitions gamma x zeta (eq. 8) in
# the paper's narrowing pipe. sweep.json puts shc-analyze's predicted onset-to-onset
# interval of each network beside the simulated slip loss per metre and speed (means and
# seed sd over three seeds); plots/ draws a map of each.
#   wormtune sweep configs/sweep/shc_gamma_zeta.yaml      (81 points x 3 runs)
base:
  controller: {type: shc_feedback}   # every other key: the paper's values (config.h)
  pipe: {preset: paper_narrowing}
parameters:
  - {key: controller.shc.gamma, lower: 1.5, upper: 6.0, scale: log}
  - {key: controller.shc.zeta, lower: 0.005, upper: 0.2, scale: log}
seeds: [1, 2, 3]
start_offset_m: 1.0e-7
objective: slip_loss_per_m
design: {kind: grid, levels: 9}
