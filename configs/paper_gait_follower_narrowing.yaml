# Controller D (gait_follower, docs/follower.md) through the paper's narrowing pipe: the
# fastest no-slip gait at 0.95 Hz with wide friction margins, which `wormtune gait
# configs/gait/paper_095Hz_follower.yaml` wrote, followed closed loop. SI units throughout;
# each key's unit is in its name. Keys left out keep their defaults (lib/wormtune/config.h);
# `wormtune` rejects unknown keys.
#   wormtune simulate configs/paper_gait_follower_narrowing.yaml

seed: 1

body:
  segments: 12                 # the gait's segment count (checked against the gait file)

pipe:
  preset: paper_narrowing      # 1.6 m of 38 mm, a raised-cosine narrowing to 27 mm on [0.7, 1.016] m

controller:
  type: gait_follower
  gait_follower:
    file: ../results/gait/paper_095Hz_follower/gait.csv   # relative to this file; a gait.json names the gait.csv beside it
    length_gain_N_per_m: 50.0        # free segments: force per metre of length error
    rate_gain_N_s_per_m: 25.0        # ... and per m/s of length-rate error
    normal_gain_per_s: 80.0          # anchors: dF/dt per newton of normal-force error
    slip_gain_N_per_m: 0.0           # anchors: force per metre of slip in one control period
    friction_margin: 0.7             # anchors press so that |T| <= 0.7 mu N
    mu_static_estimate: 0.12         # the friction coefficient the controller assumes
    steep_slope: 0.05                # an anchor on a wall steeper than 0.05 mu only keeps contact
    touch_normal_N: 0.5              # a mean normal force above this is a touch-down
    search_speed_mps: 0.4            # a late segment shortens at this rate to find the wall
    search_floor_m: 0.012            # ... down to this length
    max_wait_s: 0.15                 # the wave waits at most this long for a late touch-down
    closure: false                   # free lengths between two anchors sum to their distance
    max_rate_scale: 1.1              # the clock may run this much faster where the stride shrinks
  limits:                            # D's forces stay within these (the gait's own bounds)
    max_N: 50.0
    min_N: -80.0

sim:
  duration_s: 14.0
  dt_max_s: 0.001
  control_dt_s: 0.001

output:
  dir: results/paper_gait_follower_narrowing
  every_s: 0.01
