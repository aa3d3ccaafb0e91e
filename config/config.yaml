# Every parameter and scenario of the paper (Sensors 2023, 23(13), 5978). Rules read these
# through params:, so changing a value reruns exactly the jobs it affects.
baseline:            # section 3.3
  eta: 0.0146
  gamma: 0.0
  kappa: 316.23
  R: 300.0
  omega: 0.1
  phi0: 0.0          # Fig. 2 caption (the text says 2 pi/3; only the time origin differs)
  w_d: 3.0
  rho: 4.78
  theta_e: 0.035

solver:
  rtol: 1.0e-10
  atol: 1.0e-12

single:              # Figs. 3-6: single pluck from rest, tau = 0 at first contact
  t_end: 500.0
  n_samples: 5001
  vary: omega        # plucking speed v_p = R omega varied through omega at fixed R

fig2:                # single pluck, MDTM against RK
  w_d: 0.6
  gamma: 0.01
  speed: 30.0
  t_end: 200.0

fig3:                # plucking speed (the speeds of Figs. 3a and 4 and of errata E5 live here)
  axis: speed                             # the swept quantity (speed or w_d)
  speeds: [15.0, 24.0, 32.0, 40.0]       # S1..S4
  sweep: {min: 5.0, max: 60.0, n: 220}
fig4:
  points: [0, 2, 3]                       # S1, S3, S4 of fig3.speeds (0-based positions)

fig5:                # overlap length at the baseline speed
  axis: w_d
  overlaps: [0.5, 1.3, 2.0, 2.8]          # S1..S4
  sweep: {min: 0.1, max: 7.0, n: 220}
fig6:
  points: [0, 1, 2]                       # S1, S2, S3 of fig5.overlaps

periodic:
  zone: rising       # eq. (24); the zone that reproduces Figs. 7b and 8 (see README)
  dt_sample: 0.05
fig7:
  a: {omega: 0.01, revolutions: 4}
  b: {omega: 0.05, revolutions: 5}
fig8:
  omega: 0.17
  revolutions: 5

error_study:         # beyond the paper: how far does single-stage Laplace-Pade hold? (issue 3)
  cases:
    fig2: {w_d: 0.6, speed: 30.0}
    baseline: {w_d: 3.0, speed: 30.0}
  gammas: [0.0, 0.001, 0.005, 0.01, 0.02, 0.05]
  pade_orders: [3, 5, 8]
  t_end: 500.0
  n_samples: 501
  horizon_fraction: 0.01   # "usable" until the error exceeds 1 % of max |x|

parameters:          # the dimensional chain (Tables 1 and A1 -> eqs. 4-5), issue 6
  tables: ["1", "A1"]
  length_scale_m: 1.0e-4   # W: our choice (not in the paper); R = 300 W = 30 mm, w_d = 3 W

appendix_b:          # Fig. A1: the Table A1 harvester plucked periodically
  table: A1
  pluck_frequency_hz: 19.5   # Appendix B
  paper_period_ms: 50.3      # Appendix B's printed period (1/19.5 Hz = 51.3 ms; see E7)
  revolutions: 4
  free_periods: 3            # free vibration shown after the fourth pass, in plucking periods
  # Not given by the paper or Table A1 (Ref. [37]'s load, damping, contact stiffness and
  # plectrum geometry are not stated): the section 3.3 dimensionless eta, kappa, R, w_d and
  # rho are reused, with the length scale above.
  zone: rising
  dt_ms: 0.05

errata:              # evidence for the paper's ambiguities (report, issue 5)
  rms_windows: {min: 10.0, max: 500.0, n: 50}
  zone_cases: [[0.01, 4], [0.05, 5], [0.17, 5]]
  overlap_speeds: [10.0, 15.0, 16.0, 20.0, 24.0, 30.0, 40.0]
  laplace_speed: 24.0
claims: config/paper_claims.yaml

design:              # beyond the paper (issue 13): design maps, load, gamma, sensitivity, optimum
  method: auto       # per-cell method: auto = exact where gamma = 0 (one parallel kernel), taylor elsewhere
  dt_sample: 0.1     # sampling of x for max |x| of taylor cells (every peak parabola-refined;
                     # within 3e-4 relative, 1e-5 at 0.02; exact cells: a closed-form search)
  chunks: 2          # jobs per grid map, then gathered (same bytes for any count): one per
                     # local core; on a cluster raise it with a config file (profiles/slurm)
  zones: [rising, symmetric]
  transient: 10      # the pluck pattern is read after the first 10 passes
  map:               # periodic plucking from rest over omega x w_d
    omega: {min: 0.005, max: 0.3, n: 200}
    w_d: {min: 0.1, max: 8.0, n: 120}
    revolutions: 30
    check: true      # every cell recomputed independently: the 'converged' column
  paper_points:      # (omega, w_d) marked on the maps: Figs. 7a, 7b and 8
    - [0.01, 3.0]
    - [0.05, 3.0]
    - [0.17, 3.0]
  load:              # rho x theta_e at the baseline omega and w_d
    rho: {min: 0.1, max: 40.0, n: 40, log: true}
    theta_e: {min: 0.005, max: 0.2, n: 30, log: true}
    revolutions: 30
    t_single: 2000.0 # one pluck from rest, load energy over [0, t_single]
  si:                # the Table 1 harvester: load [kOhm] x rotation speed [rpm]
    table: "1"
    loads_kohm: {min: 1.0, max: 1000.0, n: 30, log: true}
    rpm: {min: 100.0, max: 4500.0, n: 60}
    revolutions: 30
  gamma:             # nonlinearity (taylor): gamma x omega at the baseline w_d
    gammas: {min: 0.0, max: 0.1, n: 21}
    omega: {min: 0.005, max: 0.3, n: 100}
    revolutions: 30
    t_single: 2000.0
  sensitivity:       # Sobol (SALib), uniform inputs; v_p through omega at the baseline R
    n_base: 1024     # N: N (D + 2) runs with D = 7 inputs + a dummy
    revolutions: 10
    seed: 1
    num_resamples: 200
    conf_level: 0.95
    ranges:
      eta: [0.005, 0.03]
      kappa: [100.0, 1000.0]
      w_d: [1.0, 5.0]
      v_p: [10.0, 60.0]
      rho: [1.0, 20.0]
      theta_e: [0.01, 0.1]
      gamma: [0.0, 0.1]
  optimum:           # maximise mean power over (omega, w_d, rho) under the limits
    bounds: {omega: [0.005, 0.3], w_d: [0.1, 8.0], rho: [0.5, 20.0]}
    limits:          # dimensionless: force in units of the modal stiffness x W, x in W
      max_contact_force: 600.0
      max_displacement: 40.0
    revolutions: 30
    seed: 1
    popsize: 15
    maxiter: 40
    polish_step: 0.01
    grid: {rel_width: 0.02, n: 7}   # brute-force check: 7^3 points within +-2 %
  robust:            # the robust optimum: the best mean power averaged over omega (1 + s),
    speed_band: 0.05 # s in linspace(-0.05, 0.05, 9): a rotor whose speed drifts by +-5 %
    band_points: 9
    min_pluck_fraction: 0.0  # the band's edges may miss passes (the band mean counts them);
                             # the force and displacement limits hold at every band point
    profile_points: 41       # the figure's power across the band
  refine: {factor: 10}       # map stripes: a 10x finer omega grid where neighbours differ
  fragile_margin: 2.0e-3     # a cell is fragile where a pass is decided by |delta| < 0.2 % w_d
  device:            # your own harvester in SI: snakemake design --config harvester=FILE
    rpm: {min: 60.0, max: 1200.0, n: 60}
    overlap_mm: {min: 0.05, max: 0.6, n: 30}
    speed_band: 0.05
    band_points: 9
    revolutions: 30
circuits:            # interface circuits (issue 23): the baseline beam into a diode bridge (a
                     # battery), a storage capacitor, SECE and SSHI; dimensionless, the paper's
                     # scaling (docs/architecture.md, "Circuits")
  method: taylor     # rk or taylor (the gain maps' batch cells run circuits by taylor)
  revolutions: 30    # passes of each periodic run (its mean power)
  t_single: 500.0    # one baseline pluck from rest, harvested over [0, t_single]
  diode_drop: 0.0    # y_d of every bridge (0: ideal diodes)
  voltages: {min: 0.005, max: 3.0, n: 36, log: true} # the sink voltages y_b of the bridge and
                     # SSHI; each is compared at its best y_b on this grid
  storage: {capacitance_ratio: 10.0, load: 0.5}      # c_s = C_s / C_p, rho_s across it
  sece: {efficiency: 1.0}
  sshi: {inversion: 0.8}                             # q = exp(-pi / (2 Q_L)): Q_L ~ 7
  speeds: {omega: {min: 0.02, max: 0.3, n: 15}}      # the bridge's best y_b for one pluck
                                                     # from rest, per plucking speed R omega
  gain: {omega: {min: 0.02, max: 0.3, n: 15}, w_d: {min: 0.5, max: 6.0, n: 12}}
  charging:          # a harvester (table 1 or A1, or a file) charging a capacitor from 0 V,
                     # with the baseline plectrum (its rotation rate omega)
    harvester: "1"
    capacitance_uf: 10.0
    target_v: 3.3
    passes: 20
    dt_sample: 0.02
harvester: config/harvesters/pzt5h_bimorph.yaml  # the device of the design study (a file)
modes:               # more than one beam mode (issue 37): the device of `harvester` plucked and
                     # mapped with N bending modes (docs/physical.md, "More than one mode")
  method: taylor     # rk or taylor: the closed forms solve one mode
  pluck:             # one pluck from rest: its series with each count, and a convergence table
    rpm: 600.0       # of N = 1 ... every mode the beam resolves (plectrum.physical.max_modes)
    overlap_mm: 0.5
    window_ms: 8.0   # the series' time span
    n_samples: 4001
    modes: [1, 2, 4, 8]
    t_end: 200.0     # dimensionless span of each convergence pluck (harvested energy over it)
  map:               # the design map (limits of the file) with each mode count
    rpm: {min: 60.0, max: 1200.0, n: 16}
    overlap_mm: {min: 0.05, max: 0.6, n: 12}
    revolutions: 20
    modes: [1, 4]
