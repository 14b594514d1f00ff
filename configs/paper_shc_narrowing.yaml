# Controller B (SHC timing with anchor and progress modes, eqs. 7-15) through the
# paper's narrowing pipe.
# SI units throughout; each key's unit is in its name. Keys left out keep their defaults
# (lib/wormtune/config.h); `wormtune` rejects unknown keys.

seed: 1

# The worm: n rhombus segments (n + 1 nodes) joined by torsion springs.
body:
  segments: 12
  node_mass_kg: 0.1
  link_length_m: 0.04          # l0, also every segment's rest length
  spring_K_N: 13.0             # K of the tangent spring S(l)
  torsion_k_Nm_per_rad: 1.0
  damping_Ns_per_m: 0.1        # a small damper (docs/physics.md, "Damping"); 0 is the paper's undamped body
  initial_length_m: 0.04       # start at rest
  start_m: 0.0                 # tail node position at t = 0

# Coulomb friction at the wall (isotropic: mu_kinetic_backward < 0).
friction:
  mu_static: 0.12
  mu_kinetic: 0.10
  mu_kinetic_backward: -1.0

# The paper's test pipe: 1.6 m of 38 mm with a raised-cosine narrowing to 27 mm on
# [0.7, 1.016] m (from the preset; explicit pipe keys here would override it).
pipe:
  preset: paper_narrowing

# How a new contact starts: the paper's slide-speed rule.
contact:
  new_contact_rule: paper
  new_contact_slide_speed_mps: 0.004

# Controller B: each segment anchors while its SHC node is active, else progresses; the
# SHC noise is the constant eps. The paper's values and docs/model.md's readings.
controller:
  type: shc
  shc:                         # the SHC network, eqs. 7-9
    alpha_per_s: 200.0
    gamma: 3.0
    zeta: 0.025
    eps: 1.0e-12               # baseline noise
    threshold: 0.9             # a node is active (its segment anchors) above this
    waves: 2                   # waves along the body: 6 segments each (eq. 8)
  anchor:                      # anchor mode, eqs. 10-13
    G_max_N: 20.0              # onset decrement: 0 N at the tail segment, this at the head
    P_s_N_per_m_s: 5.0e5       # slip gain (the paper: 5e6; docs/controllers.md explains)
    P_N_per_s: 10.0            # normal-force gain
    eps_slip_m: 1.0e-6         # slip below 0.001 mm counts as none
    N_set_N: 15.0              # normal-force set point
    onset_after_decrement: true  # eq. 13's "F at onset" is the decremented force
    limit_jumps: false         # the per-step limits do not cap the G jumps
  limits:                      # every SHC force, every control step
    max_N: 50.0
    min_N: -80.0
    max_rise_N: 10.0
    max_drop_N: 5.0
  progress:                    # progress mode, eq. 14
    R_N: 100.0
    c1: 0.6
    c2: 0.4
    fbar: dwell                # 1 / (mean onset interval of one node), about 5.7 Hz
    fbar_scale: 1.0
    jacobian_ratio: false      # J ratios 1

# Time: 14 s simulated in body steps of at most 1 ms; the controller acts every 1 ms.
sim:
  duration_s: 14.0
  dt_max_s: 0.001
  dt_min_s: 1.0e-7
  control_dt_s: 0.001
  event_dt_s: 0.001            # = dt_max_s: event localisation off
  stop_at_pipe_end: true

# Results: summary and time series every 10 ms.
output:
  dir: results/paper_shc_narrowing
  every_s: 0.01
