# Every checkable statement of the paper (Sensors 2023, 23(13), 5978), with how we measure it
# and a tolerance. The scorecard rule computes each verdict from results/tables; nothing here
# is a result (rules: src/plectrum/scorecard.py, and the report's "How verdicts are computed").
#
# Claims name their scenario by parameters, never by position: a table argument is a selector
# {in: <glob under results/tables>, <recorded parameter>: <value>, ...}; a claim whose scenario
# is not in this run is "not evaluated". The tolerance states the error measure: {rel: r} is
# |ours - paper| / |paper|, {abs: a} is |ours - paper|. RMS tolerances: 5 % relative (the paper
# prints three digits and does not state the RMS window; E1 examines the window).
# explained_by: side calculations on the errata tables, kind "reading" (the same measure under
# an alternative reading of the paper is within tolerance) or "inconsistency" (a computed check
# that the paper's value contradicts another of its values under every reading).
scenarios:   # the selectors used below (YAML anchors)
  fig3_S1: &fig3_S1 {in: "fig3/S*.parquet", speed: 15.0, w_d: 3.0}
  fig3_S3: &fig3_S3 {in: "fig3/S*.parquet", speed: 32.0, w_d: 3.0}
  fig3_S4: &fig3_S4 {in: "fig3/S*.parquet", speed: 40.0, w_d: 3.0}
  fig5_S1: &fig5_S1 {in: "fig5/S*.parquet", speed: 30.0, w_d: 0.5}
  fig5_S2: &fig5_S2 {in: "fig5/S*.parquet", speed: 30.0, w_d: 1.3}
  fig5_S3: &fig5_S3 {in: "fig5/S*.parquet", speed: 30.0, w_d: 2.0}
  speed_sweep: &speed_sweep {in: "fig3/sweep.csv", axis: speed, w_d: 3.0}
  overlap_sweep: &overlap_sweep {in: "fig5/sweep.csv", axis: w_d, speed: 30.0}
  fig7a: &fig7a {in: "periodic/*_passes.csv", omega: 0.01, revolutions: {min: 2}}
  fig7b: &fig7b {in: "periodic/*_passes.csv", omega: 0.05, revolutions: {min: 3}}
  fig7a_series: &fig7a_series {in: "periodic/*.parquet", omega: 0.01}
  fig7b_series: &fig7b_series {in: "periodic/*.parquet", omega: 0.05}
  fig8: &fig8 {in: "periodic/*_passes.csv", omega: 0.17, revolutions: 5}
  fig2_mdtm: &fig2_mdtm {in: "fig2/*.parquet", method: mdtm, gamma: 0.01, w_d: 0.6, speed: 30.0}
  fig2_rk: &fig2_rk {in: "fig2/*.parquet", method: rk, gamma: 0.01, w_d: 0.6, speed: 30.0}
  rms_window: &rms_window errata/rms_window.csv

claims:
  - id: fig4_rms_S1
    where: Fig. 4 / sec. 4.1
    claim: RMS output voltage at S1 (v_p = 15)
    paper: 0.0484
    measure: {name: summary, table: *fig3_S1, key: rms_voltage}
    tolerance: {rel: 0.05}
    explained_by:
      - kind: reading
        text: RMS over the best-fitting window
        measure: {name: rms_at_best_window, table: *fig3_S1, window_table: *rms_window}
    failure: outside 5 % over the whole run and over the best-fitting window
    errata: E1
  - id: fig4_rms_S3
    where: Fig. 4 / sec. 4.1
    claim: RMS output voltage at S3 (v_p = 32)
    paper: 0.0572
    measure: {name: summary, table: *fig3_S3, key: rms_voltage}
    tolerance: {rel: 0.05}
    explained_by:
      - kind: reading
        text: RMS over the best-fitting window
        measure: {name: rms_at_best_window, table: *fig3_S3, window_table: *rms_window}
    failure: outside 5 % over the whole run and over the best-fitting window
    errata: E1
  - id: fig4_rms_S4
    where: Fig. 4 / sec. 4.1
    claim: RMS output voltage at S4 (v_p = 40)
    paper: 0.0493
    measure: {name: summary, table: *fig3_S4, key: rms_voltage}
    tolerance: {rel: 0.05}
    explained_by:
      - kind: reading
        text: RMS over the best-fitting window
        measure: {name: rms_at_best_window, table: *fig3_S4, window_table: *rms_window}
    failure: outside 5 % over the whole run and over the best-fitting window
    errata: E1
  - id: fig6_rms_S1
    where: Fig. 6 / sec. 4.1
    claim: RMS output voltage at S1 (w_d = 0.5)
    paper: 0.0018
    measure: {name: summary, table: *fig5_S1, key: rms_voltage}
    tolerance: {rel: 0.05}
    explained_by:
      - kind: reading
        text: RMS over the best-fitting window
        measure: {name: rms_at_best_window, table: *fig5_S1, window_table: *rms_window}
      - kind: inconsistency
        text: no RMS window brings this value and Fig. 4's S1 value both within 5 %
        measure: {name: no_common_window, table: *fig5_S1, reference: *fig3_S1,
                  window_table: *rms_window, rel: 0.05}
    failure: outside 5 % over the whole run and over the best-fitting window
    errata: E1
  - id: fig6_rms_S2
    where: Fig. 6 / sec. 4.1
    claim: RMS output voltage at S2 (w_d = 1.3)
    paper: 0.0122
    measure: {name: summary, table: *fig5_S2, key: rms_voltage}
    tolerance: {rel: 0.05}
    explained_by:
      - kind: reading
        text: RMS over the best-fitting window
        measure: {name: rms_at_best_window, table: *fig5_S2, window_table: *rms_window}
      - kind: inconsistency
        text: no RMS window brings this value and Fig. 4's S1 value both within 5 %
        measure: {name: no_common_window, table: *fig5_S2, reference: *fig3_S1,
                  window_table: *rms_window, rel: 0.05}
    failure: outside 5 % over the whole run and over the best-fitting window
    errata: E1
  - id: fig6_rms_S3
    where: Fig. 6 / sec. 4.1
    claim: RMS output voltage at S3 (w_d = 2.0)
    paper: 0.0287
    measure: {name: summary, table: *fig5_S3, key: rms_voltage}
    tolerance: {rel: 0.05}
    explained_by:
      - kind: reading
        text: RMS over the best-fitting window
        measure: {name: rms_at_best_window, table: *fig5_S3, window_table: *rms_window}
    failure: outside 5 % over the whole run and over the best-fitting window
    errata: E1
  - id: fig4_S3_largest
    where: Fig. 4 / sec. 4.1
    claim: the displacement at S3 (v_p = 32) is greater than at S1 (15) and S4 (40)
    expect: true
    measure: {name: peak_order, largest: *fig3_S3, others: [*fig3_S1, *fig3_S4]}
  - id: fig6_grows_with_overlap
    where: Fig. 6 / sec. 4.1
    claim: the free vibration grows with the overlap length (w_d = 0.5 < 1.3 < 2.0)
    expect: true
    measure: {name: increasing_peaks, tables: [*fig5_S1, *fig5_S2, *fig5_S3]}
  - id: fig3b_critical_speed
    where: Fig. 3b / sec. 4.1
    claim: below a critical plucking speed the separation time saturates (loss of contact)
    expect: true
    measure: {name: saturates_below_critical, table: *speed_sweep}
  - id: fig3c_optimum_speed
    where: Fig. 3c / sec. 4.1
    claim: an optimal plucking speed maximises the linear impulse
    expect: true
    measure: {name: interior_maximum, table: *speed_sweep, column: impulse, by: speed}
  - id: fig5c_impulse_monotone
    where: Fig. 5c / sec. 4.1
    claim: the linear impulse grows monotonically with the overlap length
    expect: true
    measure: {name: monotone_nondecreasing, table: *overlap_sweep, column: impulse, by: w_d}
  - id: fig5_critical_overlap
    where: Fig. 5b-c / sec. 4.1
    claim: separation time and impulse saturate at the critical overlap S4 = 2.8
    paper: 2.8
    measure: {name: critical_overlap, table: *overlap_sweep}
    tolerance: {rel: 0.1}
    failure: at the baseline speed contact is lost only at a much larger overlap (critical overlap per speed in E6)
    errata: E6
  - id: fig7a_period
    where: Fig. 7a / sec. 4.2
    claim: plucking period T = 628.3
    paper: 628.3
    measure: {name: period, table: *fig7a}
    tolerance: {abs: 0.05}
  - id: fig7b_period
    where: Fig. 7b / sec. 4.2
    claim: plucking period T = 125.7
    paper: 125.7
    measure: {name: period, table: {in: "periodic/*_passes.csv", omega: 0.05, revolutions: {min: 2}}}
    tolerance: {abs: 0.05}
  - id: fig8_inverse_ratio
    where: Fig. 8 / eq. (26)
    claim: the inverse frequency ratio omega_n/omega is 5.88
    paper: 5.88
    measure: {name: inverse_omega, table: {in: "periodic/*_passes.csv", omega: 0.17}}
    tolerance: {abs: 0.005}
  - id: fig7a_cycles_repeat
    where: Fig. 7a / sec. 4.2
    claim: the single-pluck free vibration repeats in every cycle
    expect: true
    measure: {name: cycles_repeat, table: *fig7a, rel: 0.01}
  - id: fig7b_first_largest
    where: Fig. 7b / sec. 4.2
    claim: the first free vibration is larger than the later ones
    expect: true
    measure: {name: first_impulse_largest, table: *fig7b}
  - id: fig7b_second_fails
    where: Fig. 7b / sec. 4.2
    claim: the plectrum fails to pluck in the second cycle
    expect: true
    measure: {name: pass_missed, table: {in: "periodic/*_passes.csv", omega: 0.05, revolutions: {min: 2}}, number: 2}
  - id: fig7b_rms_exceeds_7a
    where: Fig. 7 / sec. 4.2
    claim: the RMS output voltage of Fig. 7b exceeds that of Fig. 7a
    expect: true
    measure: {name: greater, a: *fig7b_series, b: *fig7a_series}
  - id: fig8_one_then_four_fail
    where: Fig. 8 / sec. 4.2
    claim: the first pluck succeeds and the next four fail
    expect: true
    measure: {name: plucked_pattern, table: *fig8, expected: [1]}
    failure: another pattern of plucked passes
    errata: E2
  - id: fig2_mdtm_rk_agree
    where: Fig. 2 / sec. 4.1
    claim: MDTM and RK agree (gamma = 0.01, w_d = 0.6); measured as max |x_MDTM - x_RK| / max |x_RK| over the run
    paper: 0.0
    statement: strong agreement
    measure: {name: relative_difference, a: *fig2_mdtm, b: *fig2_rk, column: x}
    tolerance: {abs: 0.01}
    failure: for gamma != 0 the single release closed form drifts away from RK within a few periods (error study)
    errata: E8
