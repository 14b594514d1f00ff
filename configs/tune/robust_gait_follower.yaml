# Tuning controller D (gait_follower, docs/follower.md) robustly: its feedback gains,
# friction margin, touch threshold, search and wait for the least CVaR (worst 20% of the
# runs) of the slip loss per metre over 16 pipes drawn from robust_shc_c.yaml's
# distribution, passing every run at a mean speed of at least 0.137 m/s (80% of its gait's
# 171 mm/s); the answer chosen among the best 5 points on 16 other draws, then checked on
# the same 100 held-out draws as robust A, B and C (robustness.seeds).
#   wormtune tune configs/tune/robust_gait_follower.yaml --jobs 2
#   (results/tune/robust_gait_follower/)
# Its draws, seeds, objective, budget and algorithm are those of robust_shc_c.yaml; only the
# controller, its parameters (those of gait_follower.yaml) and the speed bound differ.
base:
  controller:
    type: gait_follower
    # relative to this file; the other keys hold their defaults
    gait_follower: {file: ../../results/gait/paper_095Hz_follower/gait.csv}
  sim: {duration_s: 24}            # a 2.4 m pipe at 0.1 m/s
parameters:
  - {key: controller.gait_follower.length_gain_N_per_m, lower: 10, upper: 5000, scale: log}
  - {key: controller.gait_follower.rate_gain_N_s_per_m, lower: 0.5, upper: 50, scale: log}
  - {key: controller.gait_follower.normal_gain_per_s, lower: 1, upper: 500, scale: log}
  - {key: controller.gait_follower.slip_gain_N_per_m, lower: 0, upper: 2000}   # higher only adds slip
  - {key: controller.gait_follower.friction_margin, lower: 0.3, upper: 1.0}
  - {key: controller.gait_follower.steep_slope, lower: 0.02, upper: 1.5, scale: log}
  - {key: controller.gait_follower.touch_normal_N, lower: 0.1, upper: 10, scale: log}
  - {key: controller.gait_follower.search_speed_mps, lower: 0.02, upper: 0.5, scale: log}
  - {key: controller.gait_follower.max_wait_s, lower: 0, upper: 0.3}
scenarios:
  - name: pipes
    random:
      length_m: [1.6, 2.4]
      narrowings: {count: [0, 3], length_m: [0.1, 0.35], radius_m: [0.024, 0.034]}
      widenings: {count: [0, 2], length_m: [0.1, 0.35], radius_m: [0.040, 0.042]}
      mu_static: [0.096, 0.144]      # the paper's 0.12 and 0.10, +-20%
      mu_kinetic: [0.08, 0.12]
draw_seed: 1
seeds: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16]
objective: {metric: slip_loss_per_m, aggregate: cvar, alpha: 0.2}
constraints:
  min_speed_mps: 0.137
  min_pass_rate: 1.0
algorithm: {name: cmaes, seed: 1}
stop: {evaluations: 300}
validation:
  seeds: [1001, 1002, 1003, 1004, 1005, 1006, 1007, 1008, 1009, 1010, 1011, 1012, 1013, 1014, 1015, 1016]
  top: 5
robustness:
  seeds: [2001, 2002, 2003, 2004, 2005, 2006, 2007, 2008, 2009, 2010, 2011, 2012, 2013, 2014, 2015, 2016, 2017, 2018, 2019, 2020, 2021, 2022, 2023, 2024, 2025, 2026, 2027, 2028, 2029, 2030, 2031, 2032, 2033, 2034, 2035, 2036, 2037, 2038, 2039, 2040, 2041, 2042, 2043, 2044, 2045, 2046, 2047, 2048, 2049, 2050, 2051, 2052, 2053, 2054, 2055, 2056, 2057, 2058, 2059, 2060, 2061, 2062, 2063, 2064, 2065, 2066, 2067, 2068, 2069, 2070, 2071, 2072, 2073, 2074, 2075, 2076, 2077, 2078, 2079, 2080, 2081, 2082, 2083, 2084, 2085, 2086, 2087, 2088, 2089, 2090, 2091, 2092, 2093, 2094, 2095, 2096, 2097, 2098, 2099, 2100]
  finer_step: false
