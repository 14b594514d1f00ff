# Tuning controller B (SHC, anchoring without contact feedback) robustly: for the least CVaR (worst 20% of the runs) of
# the slip loss per metre over 16 pipes drawn from one distribution (0-3 narrowings down to
# 24 mm and 0-2 widenings up to 42 mm in a 1.6-2.4 m pipe, friction +-20%), passing every
# run at a mean speed of at least 0.1 m/s; the answer chosen among the best 5 points on 16
# other draws, then checked on 100 held-out draws (robustness.seeds).
#   wormtune tune configs/tune/robust_shc_b.yaml --jobs 2     (results/tune/robust_shc_b/)
# robust_sine_a.yaml, robust_shc_b.yaml and robust_shc_c.yaml share everything but the
# controller and its parameters (docs/robust-tuning.md).
base:
  controller: {type: shc}            # every other key: the paper's values (config.h)
  sim: {duration_s: 24}            # a 2.4 m pipe at 0.1 m/s
parameters:
  - {key: controller.shc.gamma, lower: 1.5, upper: 6.0, scale: log}
  - {key: controller.shc.zeta, lower: 0.005, upper: 0.2, scale: log}
  - {key: controller.anchor.G_max_N, lower: 0, upper: 50}
  - {key: controller.anchor.P_s_N_per_m_s, lower: 1.0e+4, upper: 1.0e+7, scale: log}
  - {key: controller.anchor.P_N_per_s, lower: 0.5, upper: 100, scale: log}
  - {key: controller.anchor.N_set_N, lower: 2, upper: 40}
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
  min_speed_mps: 0.1
  min_pass_rate: 1.0
  shc_screen: {interval_min_s: 0.03, interval_max_s: 0.6}
algorithm: {name: cmaes, seed: 1}
stop: {evaluations: 300}
validation:
  seeds: [1001, 1002, 1003, 1004, 1005, 1006, 1007, 1008, 1009, 1010, 1011, 1012, 1013, 1014, 1015, 1016]
  top: 5
robustness:
  seeds: [2001, 2002, 2003, 2004, 2005, 2006, 2007, 2008, 2009, 2010, 2011, 2012, 2013, 2014, 2015, 2016, 2017, 2018, 2019, 2020, 2021, 2022, 2023, 2024, 2025, 2026, 2027, 2028, 2029, 2030, 2031, 2032, 2033, 2034, 2035, 2036, 2037, 2038, 2039, 2040, 2041, 2042, 2043, 2044, 2045, 2046, 2047, 2048, 2049, 2050, 2051, 2052, 2053, 2054, 2055, 2056, 2057, 2058, 2059, 2060, 2061, 2062, 2063, 2064, 2065, 2066, 2067, 2068, 2069, 2070, 2071, 2072, 2073, 2074, 2075, 2076, 2077, 2078, 2079, 2080, 2081, 2082, 2083, 2084, 2085, 2086, 2087, 2088, 2089, 2090, 2091, 2092, 2093, 2094, 2095, 2096, 2097, 2098, 2099, 2100]
  finer_step: false
