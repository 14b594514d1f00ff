# The paper's controller comparison extended by controller D (gait_follower, docs/follower.md):
# configs/paper_reproduce.yaml's plan, its entries and numbers unchanged, plus D following the
# 0.95 Hz no-slip gait of results/gait/paper_095Hz_follower (wide margins). D starts on the
# gait's trajectory (its anchors on the wall, at body.start_m) rather than at rest.
#   wormtune reproduce configs/paper_reproduce_extended.yaml --out results/reproduce_extended
#
# SI units; each key's unit is in its name.
#
#   base:  the config every run starts from (the keys of configs/*.yaml), except pipe:
#          each entry names its pipes. Keys left out keep their defaults (the paper's values,
#          and the small default damper of README, "Damping").
#   seeds: the noise-driven controllers (the SHC ones, B and C) run once per seed.
#   start_offset_m: the k-th seed's runs (k = 0, 1, ...) start k * start_offset_m further
#          along the pipe, and every controller runs once per seed, the sine too. The
#          stick/slip decisions amplify round-off, so each start is another realisation of the
#          same gait, and the spread over them says how far one run can be trusted.
#   runs:  the controllers to compare. name: letters, digits, '_', '-' (columns and
#          directories); label: for tables and plots; paper: the Table 3 column it is
#          compared with (A or C); controller: keys overriding base.controller;
#          pipes: paper_narrowing (1.6 m, 38 -> 27 mm) and/or straight (1.6 m, 38 mm);
#          fit: {entry, segment, pipe}: a sine entry fitted, before it runs, to segment
#          `segment` (1..n from the tail) of another entry's runs in `pipe` over the seeds.

base:
  seed: 1
  body:
    segments: 12
    node_mass_kg: 0.1
    link_length_m: 0.04
    spring_K_N: 13.0
    torsion_k_Nm_per_rad: 1.0
  friction:
    mu_static: 0.12
    mu_kinetic: 0.10
  contact:
    new_contact_rule: paper
  sim:
    duration_s: 14.0           # the paper's trial; a run also stops when the head leaves the pipe
    dt_max_s: 0.001
    control_dt_s: 0.001
  output:
    every_s: 0.01              # time series for the plots

seeds: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20]
start_offset_m: 1.0e-7

runs:
  # A, eq. 6: F_i = min(clip_N, A sin(2 pi (f t + waves i / n)) + b).
  - name: A
    label: "clipped sine, eq. 6 (-62.5..50 N)"
    paper: A
    controller:
      type: sine
      sine: {amplitude_N: 70.0, offset_N: 7.5, clip_N: 50.0, frequency_Hz: 0.95, waves: 2.0}
    pipes: [paper_narrowing, straight]

  # The paper says A was fit to C's forces (range -80..50 N), yet eq. 6 spans -62.5..50 N
  # (MODEL.md section 6, AMBIGUOUS). This is eq. 6's waveform mapped onto -80..50 N: clip
  # at 50 N, b - A = -80 N, and (clip - b) / A = 42.5 / 70 as in eq. 6, so the same share
  # of each cycle is clipped. The paper's "clip at 70% of A, mean at 10% of A" cannot both
  # hold with this range (here clip/A = 0.62, b/A = 0.01).
  - name: A_C_range
    label: "clipped sine over C's force range (-80..50 N)"
    paper: A
    controller:
      type: sine
      sine: {amplitude_N: 80.9, offset_N: 0.9, clip_N: 50.0, frequency_Hz: 0.95, waves: 2.0}
    pipes: [paper_narrowing, straight]

  # B: the SHC network (eqs. 7-9) with anchor and progress modes, fixed noise.
  - name: B
    label: "SHC, no feedback"
    controller: {type: shc}
    pipes: [paper_narrowing, straight]

  # C: B plus contact-force feedback on the noise (eq. 16).
  - name: C
    label: "SHC with contact-force feedback"
    paper: C
    controller: {type: shc_feedback}
    pipes: [paper_narrowing, straight]

  # The paper's own pipeline (section 5.1): controller A fitted to C's output on segment 6
  # in the narrowing pipe, pooled over the seeds, then run. Its amplitude, offset, clip,
  # frequency and waves come from the fit (fit_A_fit.json beside the runs); the sine keys
  # of the base (the ramp) stay.
  - name: A_fit
    label: "clipped sine fitted to C's segment 6 (narrowing pipe, every seed)"
    paper: A
    controller: {type: sine}
    fit: {entry: C, segment: 6, pipe: paper_narrowing}
    pipes: [paper_narrowing, straight]

  # D: the no-slip gait of `wormtune gait` (results/gait/paper_095Hz_follower), followed closed loop.
  - name: D
    label: "gait follower (0.95 Hz no-slip gait, closed loop)"
    controller:
      type: gait_follower
      gait_follower: {file: ../results/gait/paper_095Hz_follower/gait.csv}
    pipes: [paper_narrowing, straight]
