# Every checkable statement of the paper (Sensors 2023, 23(13), 5978), with how we measure it
# and a tolerance. The scorecard rule computes each verdict from results/tables; nothing here
# is a result. Table paths are relative to results/tables/. RMS tolerances: 5 % relative (the
# paper prints three digits and does not state the RMS window; E1 examines the window).
claims:
  - id: fig4_rms_S1
    where: Fig. 4 / sec. 4.1
    claim: RMS output voltage at S1 (v_p = 15)
    paper: 0.0484
    measure: {name: summary, table: fig3/S1.parquet, key: rms_voltage}
    tolerance: {rel: 0.05}
    explained_by: {name: rms_at_best_window, table: fig3/S1.parquet, window_table: errata/rms_window.csv}
    explanation: within tolerance over the best-fitting RMS window
    failure: outside 5 % over 0 <= tau <= 500 and over every window
    errata: E1
  - id: fig4_rms_S3
    where: Fig. 4 / sec. 4.1
    claim: RMS output voltage at S3 (v_p = 32)
    paper: 0.0572
    measure: {name: summary, table: fig3/S3.parquet, key: rms_voltage}
    tolerance: {rel: 0.05}
    explained_by: {name: rms_at_best_window, table: fig3/S3.parquet, window_table: errata/rms_window.csv}
    explanation: within tolerance over the best-fitting RMS window
    failure: outside 5 % over 0 <= tau <= 500 and over every window
    errata: E1
  - id: fig4_rms_S4
    where: Fig. 4 / sec. 4.1
    claim: RMS output voltage at S4 (v_p = 40)
    paper: 0.0493
    measure: {name: summary, table: fig3/S4.parquet, key: rms_voltage}
    tolerance: {rel: 0.05}
    explained_by: {name: rms_at_best_window, table: fig3/S4.parquet, window_table: errata/rms_window.csv}
    explanation: within tolerance over the best-fitting RMS window
    failure: outside 5 % over 0 <= tau <= 500 and over every window
    errata: E1
  - id: fig6_rms_S1
    where: Fig. 6 / sec. 4.1
    claim: RMS output voltage at S1 (w_d = 0.5)
    paper: 0.0018
    measure: {name: summary, table: fig5/S1.parquet, key: rms_voltage}
    tolerance: {rel: 0.05}
    explained_by: {name: rms_at_best_window, table: fig5/S1.parquet, window_table: errata/rms_window.csv}
    explanation: within tolerance over the best-fitting RMS window
    failure: outside 5 % over every window; its ratio to Fig. 4's values differs from ours
    errata: E1, E6
  - id: fig6_rms_S2
    where: Fig. 6 / sec. 4.1
    claim: RMS output voltage at S2 (w_d = 1.3)
    paper: 0.0122
    measure: {name: summary, table: fig5/S2.parquet, key: rms_voltage}
    tolerance: {rel: 0.05}
    explained_by: {name: rms_at_best_window, table: fig5/S2.parquet, window_table: errata/rms_window.csv}
    explanation: within tolerance over the best-fitting RMS window
    failure: outside 5 % over 0 <= tau <= 500 and over every window
    errata: E1
  - id: fig6_rms_S3
    where: Fig. 6 / sec. 4.1
    claim: RMS output voltage at S3 (w_d = 2.0)
    paper: 0.0287
    measure: {name: summary, table: fig5/S3.parquet, key: rms_voltage}
    tolerance: {rel: 0.05}
    explained_by: {name: rms_at_best_window, table: fig5/S3.parquet, window_table: errata/rms_window.csv}
    explanation: within tolerance over the best-fitting RMS window
    failure: outside 5 % over 0 <= tau <= 500 and over every window
    errata: E1
  - id: fig4_S3_largest
    where: Fig. 4 / sec. 4.1
    claim: the displacement at S3 is greater than at S1 and S4
    expect: true
    measure: {name: peak_order, largest: fig3/S3.parquet, others: [fig3/S1.parquet, fig3/S4.parquet]}
  - id: fig6_grows_with_overlap
    where: Fig. 6 / sec. 4.1
    claim: the free vibration grows with the overlap length (S1 < S2 < S3)
    expect: true
    measure: {name: increasing_peaks, tables: [fig5/S1.parquet, fig5/S2.parquet, fig5/S3.parquet]}
  - id: fig3b_critical_speed
    where: Fig. 3b / sec. 4.1
    claim: below a critical plucking speed the separation time saturates (loss of contact)
    expect: true
    measure: {name: saturates_below_critical, table: fig3/sweep.csv}
  - id: fig3c_optimum_speed
    where: Fig. 3c / sec. 4.1
    claim: an optimal plucking speed maximises the linear impulse
    expect: true
    measure: {name: interior_maximum, table: fig3/sweep.csv, column: impulse, by: speed}
  - id: fig5c_impulse_monotone
    where: Fig. 5c / sec. 4.1
    claim: the linear impulse grows monotonically with the overlap length
    expect: true
    measure: {name: monotone_nondecreasing, table: fig5/sweep.csv, column: impulse, by: w_d}
  - id: fig5_critical_overlap
    where: Fig. 5b-c / sec. 4.1
    claim: separation time and impulse saturate at the critical overlap S4 = 2.8
    paper: 2.8
    measure: {name: critical_overlap, table: fig5/sweep.csv}
    tolerance: {rel: 0.1}
    failure: at the baseline speed contact is lost only at a much larger overlap (critical overlap per speed in E6)
    errata: E6
  - id: fig7a_period
    where: Fig. 7a / sec. 4.2
    claim: plucking period T = 628.3
    paper: 628.3
    measure: {name: period, table: periodic/a_revolutions.csv}
    tolerance: {abs: 0.05}
  - id: fig7b_period
    where: Fig. 7b / sec. 4.2
    claim: plucking period T = 125.7
    paper: 125.7
    measure: {name: period, table: periodic/b_revolutions.csv}
    tolerance: {abs: 0.05}
  - id: fig8_inverse_ratio
    where: Fig. 8 / eq. (26)
    claim: the inverse frequency ratio omega_n/omega is 5.88
    paper: 5.88
    measure: {name: inverse_omega, table: periodic/fig8_revolutions.csv}
    tolerance: {abs: 0.005}
  - id: fig7a_cycles_repeat
    where: Fig. 7a / sec. 4.2
    claim: the single-pluck free vibration repeats in every cycle
    expect: true
    measure: {name: cycles_repeat, table: periodic/a_revolutions.csv, rel: 0.01}
  - id: fig7b_first_largest
    where: Fig. 7b / sec. 4.2
    claim: the first free vibration is larger than the later ones
    expect: true
    measure: {name: first_impulse_largest, table: periodic/b_revolutions.csv}
  - id: fig7b_second_fails
    where: Fig. 7b / sec. 4.2
    claim: the plectrum fails to pluck in the second cycle (measured - is it plucked?)
    expect: false
    measure: {name: revolution_plucked, table: periodic/b_revolutions.csv, revolution: 2}
  - id: fig7b_rms_exceeds_7a
    where: Fig. 7 / sec. 4.2
    claim: the RMS output voltage of Fig. 7b exceeds that of Fig. 7a
    expect: true
    measure: {name: greater, a: periodic/b.parquet, b: periodic/a.parquet}
  - id: fig8_one_then_four_fail
    where: Fig. 8 / sec. 4.2
    claim: the first pluck succeeds and the next four fail
    expect: true
    measure: {name: plucked_pattern, table: periodic/fig8_revolutions.csv, expected: [1]}
  - id: fig2_mdtm_rk_agree
    where: Fig. 2 / sec. 4.1
    claim: MDTM and RK agree (gamma = 0.01, w_d = 0.6), max |x_MDTM - x_RK| / max |x|
    paper: 0.0
    statement: strong agreement
    measure: {name: relative_difference, a: fig2/mdtm.parquet, b: fig2/rk.parquet, column: x}
    tolerance: {abs: 0.01}
    failure: for gamma != 0 the single release closed form drifts away from RK within a few periods (error study)
    errata: E8
