# Controller C's anchoring gains: the most anchoring force G_max_N against the normal-force
# set point N_set_N, in the paper's narrowing pipe and the straight pipe, three seeds each.
#   wormtune sweep configs/sweep/anchor_gains.yaml       (49 points x 6 runs)
base:
  controller: {type: shc_feedback}
parameters:
  - {key: controller.anchor.G_max_N, lower: 0, upper: 50}
  - {key: controller.anchor.N_set_N, lower: 2, upper: 40}
scenarios:
  - name: narrowing
    set: {pipe: {preset: paper_narrowing}}
  - name: straight
    set: {pipe: {preset: straight}}
seeds: [1, 2, 3]
start_offset_m: 1.0e-7
objective: slip_loss_per_m
design: {kind: grid, levels: 7}
