base:
  controller:
    type: shc_feedback
  sim:
    duration_s: 0.05
parameters:
- key: controller.shc.gamma
  lower: 1.5
  upper: 6.0
  scale: log
- key: controller.shc.zeta
  lower: 0.005
  upper: 0.2
  scale: log
- key: controller.anchor.G_max_N
  lower: 0
  upper: 50
- key: controller.anchor.P_s_N_per_m_s
  lower: 10000.0
  upper: 10000000.0
  scale: log
- key: controller.anchor.P_N_per_s
  lower: 0.5
  upper: 100
  scale: log
- key: controller.anchor.N_set_N
  lower: 2
  upper: 40
- key: controller.feedback.kappa
  lower: 1.0e-08
  upper: 0.0001
  scale: log
- key: controller.feedback.p
  lower: 0.5
  upper: 2.5
scenarios:
- name: pipes
  random:
    length_m:
    - 1.6
    - 9223372036854775808
    narrowings:
      count:
      - 0.0
      - 3
      length_m:
      - 0.1
      - 0.35
      radius_m:
      - 0.024
      - 0.034
    widenings:
      count:
      - 0
      - 2
      length_m:
      - 0.1
      - 0.35
      radius_m:
      - 0.04
      - 0.042
    mu_static:
    - 0.096
    - 0.144
    mu_kinetic:
    - 0.08
    - 0.12
draw_seed: 1
seeds:
- 1
- 2
objective:
  metric: slip_loss_per_m
  aggregate: cvar
  alpha: 0.2
constraints:
  min_speed_mps: 0.1
  min_pass_rate: 1.0
  shc_screen:
    interval_min_s: 0.03
    interval_max_s: 0.6
algorithm:
  name: cmaes
  seed: 1
stop:
  evaluations: 2
validation:
  seeds:
  - 1001
  - 1002
  - 1003
  - 1004
  - 1005
  - 1006
  - 1007
  - 1008
  - 1009
  - 1010
  - 1011
  - 1012
  - 1013
  - 1014
  - 1015
  - 1016
  top: 5
robustness:
  seeds:
  - 2001
  finer_step: false
