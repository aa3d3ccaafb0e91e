# Small config for the end-to-end workflow test: same structure, coarse and short.
baseline: {eta: 0.0146, gamma: 0.0, kappa: 316.23, R: 300.0, omega: 0.1, phi0: 0.0, w_d: 3.0,
           rho: 4.78, theta_e: 0.035}
solver: {rtol: 1.0e-8, atol: 1.0e-10}
single: {t_end: 40.0, n_samples: 401, vary: omega}
fig2: {w_d: 0.6, gamma: 0.01, speed: 30.0, t_end: 30.0}
fig3: {axis: speed, speeds: [15.0, 24.0, 32.0, 40.0], sweep: {min: 5.0, max: 60.0, n: 6}}
fig4: {points: [0, 2, 3]}
fig5: {axis: w_d, overlaps: [0.5, 1.3, 2.0, 2.8], sweep: {min: 0.1, max: 7.0, n: 6}}
fig6: {points: [0, 1, 2]}
periodic: {zone: rising, dt_sample: 0.5}
fig7: {a: {omega: 0.01, revolutions: 2}, b: {omega: 0.05, revolutions: 2}}
fig8: {omega: 0.17, revolutions: 3}
error_study:
  cases: {fig2: {w_d: 0.6, speed: 30.0}}
  gammas: [0.0, 0.01]
  pade_orders: [5]
  t_end: 30.0
  n_samples: 31
  horizon_fraction: 0.01
parameters: {tables: ["1", "A1"], length_scale_m: 1.0e-4}
appendix_b: {table: A1, pluck_frequency_hz: 19.5, paper_period_ms: 50.3, revolutions: 2,
             free_periods: 1, zone: rising, dt_ms: 0.2}
errata:
  rms_windows: {min: 5.0, max: 40.0, n: 8}
  zone_cases: [[0.05, 2], [0.17, 3]]
  overlap_speeds: [15.0, 30.0]
  laplace_speed: 24.0
claims: config/paper_claims.yaml
design:
  method: auto
  dt_sample: 0.1
  chunks: 4          # >= 4: the SLURM test runs every chunk as its own cluster job
  zones: [rising, symmetric]
  transient: 10
  map: {omega: {min: 0.05, max: 0.17, n: 3}, w_d: {min: 1.0, max: 3.0, n: 2}, revolutions: 6,
        check: true}
  paper_points: [[0.05, 3.0], [0.17, 3.0]]
  load: {rho: {min: 1.0, max: 10.0, n: 2, log: true}, theta_e: {min: 0.02, max: 0.05, n: 2},
         revolutions: 4, t_single: 200.0}
  si: {table: "1", loads_kohm: {min: 5.0, max: 50.0, n: 2, log: true},
       rpm: {min: 1000.0, max: 2000.0, n: 2}, revolutions: 4}
  gamma: {gammas: {min: 0.0, max: 0.1, n: 2}, omega: {min: 0.05, max: 0.17, n: 2},
          revolutions: 4, t_single: 200.0}
  sensitivity:
    n_base: 8
    revolutions: 3
    seed: 1
    num_resamples: 20
    conf_level: 0.95
    ranges: {eta: [0.005, 0.03], kappa: [100.0, 1000.0], w_d: [1.0, 5.0], v_p: [10.0, 60.0],
             rho: [1.0, 20.0], theta_e: [0.01, 0.1], gamma: [0.0, 0.1]}
  optimum:
    bounds: {omega: [0.05, 0.2], w_d: [1.0, 5.0], rho: [1.0, 10.0]}
    limits: {max_contact_force: 600.0, max_displacement: 40.0}
    revolutions: 4
    seed: 1
    popsize: 3
    maxiter: 2
    polish_step: 0.0002
    grid: {rel_width: 0.02, n: 2}
  robust: {speed_band: 0.05, band_points: 3, min_pluck_fraction: 0.0, profile_points: 5}
  refine: {factor: 3}
  fragile_margin: 2.0e-3
  device: {rpm: {min: 100.0, max: 600.0, n: 3}, overlap_mm: {min: 0.1, max: 0.3, n: 2},
           speed_band: 0.05, band_points: 3, revolutions: 4}
circuits:
  method: taylor
  revolutions: 4
  t_single: 100.0
  diode_drop: 0.0
  voltages: {min: 0.05, max: 1.0, n: 4, log: true}
  storage: {capacitance_ratio: 10.0, load: 0.5}
  sece: {efficiency: 1.0}
  sshi: {inversion: 0.8}
  speeds: {omega: {min: 0.05, max: 0.17, n: 3}}
  gain: {omega: {min: 0.05, max: 0.17, n: 2}, w_d: {min: 1.0, max: 3.0, n: 2}}
  charging: {harvester: "1", capacitance_uf: 10.0, target_v: 3.3, passes: 2, dt_sample: 0.05}
harvester: config/harvesters/pzt5h_bimorph.yaml
modes:
  method: taylor
  pluck: {rpm: 600.0, overlap_mm: 0.5, window_ms: 4.0, n_samples: 801, modes: [1, 2, 4],
          t_end: 100.0}
  map: {rpm: {min: 120.0, max: 1200.0, n: 3}, overlap_mm: {min: 0.1, max: 0.5, n: 2},
        revolutions: 3, modes: [1, 2]}
