$schema: "https://json-schema.org/draft/2020-12/schema"
description: >-
  plectrum replication config. Applied by validate_config in workflow/config_check.py (called from
  workflow/rules/common.smk), which also refuses NaN and inf anywhere, reads "integer" as a
  YAML integer (1e300 is not one), and checks what a schema cannot: indices into scenario
  lists, RMS windows inside the simulated span, w_d < R, run sizes. Every object forbids
  unknown keys; a new block (e.g. design:) adds its own entry here.
type: object
additionalProperties: false
definitions:
  positive: {type: number, exclusiveMinimum: 0}
  count: {type: integer, minimum: 1, maximum: 10000}
  sweep:
    type: object
    additionalProperties: false
    properties:
      min: {$ref: "#/definitions/positive"}
      max: {$ref: "#/definitions/positive"}
      n: {type: integer, minimum: 2, maximum: 100000}
    required: [min, max, n]
  periodic_case:
    type: object
    additionalProperties: false
    properties:
      omega: {$ref: "#/definitions/positive"}
      revolutions: {$ref: "#/definitions/count"}
    required: [omega, revolutions]
  points:
    type: array
    items: {type: integer, minimum: 0, maximum: 10000}
    minItems: 1
properties:
  baseline:
    type: object
    additionalProperties: false
    properties:
      eta: {type: number, minimum: 0}
      gamma: {type: number}
      kappa: {$ref: "#/definitions/positive"}
      R: {$ref: "#/definitions/positive"}
      omega: {$ref: "#/definitions/positive"}
      phi0: {type: number, default: 0.0, minimum: -1.0e+6, maximum: 1.0e+6}
      w_d: {$ref: "#/definitions/positive"}
      rho: {$ref: "#/definitions/positive"}
      theta_e: {$ref: "#/definitions/positive"}
    required: [eta, gamma, kappa, R, omega, w_d, rho, theta_e]
  solver:
    type: object
    additionalProperties: false
    properties:
      rtol: {type: number, minimum: 1.0e-14, maximum: 1.0e-3, default: 1.0e-10}
      atol: {type: number, minimum: 1.0e-18, maximum: 1.0e-3, default: 1.0e-12}
  single:
    type: object
    additionalProperties: false
    properties:
      t_end: {type: number, exclusiveMinimum: 0, maximum: 1.0e+6}
      n_samples: {type: integer, minimum: 2, maximum: 5000000}
      vary: {enum: [omega, radius], default: omega}
    required: [t_end, n_samples]
  fig2:
    type: object
    additionalProperties: false
    properties:
      w_d: {$ref: "#/definitions/positive"}
      gamma: {type: number, minimum: 0}
      speed: {$ref: "#/definitions/positive"}
      t_end: {type: number, exclusiveMinimum: 0, maximum: 1.0e+6}
    required: [w_d, gamma, speed, t_end]
  fig3:
    type: object
    additionalProperties: false
    properties:
      axis: {enum: [speed, w_d], default: speed}
      speeds: {type: array, items: {$ref: "#/definitions/positive"}, minItems: 1}
      sweep: {$ref: "#/definitions/sweep"}
    required: [speeds, sweep]
  fig4:
    type: object
    additionalProperties: false
    properties:
      points: {$ref: "#/definitions/points"}
    required: [points]
  fig5:
    type: object
    additionalProperties: false
    properties:
      axis: {enum: [speed, w_d], default: w_d}
      overlaps: {type: array, items: {$ref: "#/definitions/positive"}, minItems: 1}
      sweep: {$ref: "#/definitions/sweep"}
    required: [overlaps, sweep]
  fig6:
    type: object
    additionalProperties: false
    properties:
      points: {$ref: "#/definitions/points"}
    required: [points]
  periodic:
    type: object
    additionalProperties: false
    properties:
      zone: {enum: [rising, symmetric], default: rising}
      dt_sample: {$ref: "#/definitions/positive", default: 0.05}
  fig7:
    type: object
    additionalProperties: false
    properties:
      a: {$ref: "#/definitions/periodic_case"}
      b: {$ref: "#/definitions/periodic_case"}
    required: [a, b]
  fig8: {$ref: "#/definitions/periodic_case"}
  error_study:
    type: object
    additionalProperties: false
    properties:
      cases:
        type: object
        minProperties: 1
        additionalProperties:
          type: object
          additionalProperties: false
          properties:
            w_d: {$ref: "#/definitions/positive"}
            speed: {$ref: "#/definitions/positive"}
          required: [w_d, speed]
      gammas: {type: array, items: {type: number, minimum: 0}, minItems: 1, maxItems: 100}
      pade_orders:
        type: array
        items: {type: integer, minimum: 1, maximum: 20}
        minItems: 1
        maxItems: 20
      t_end: {type: number, exclusiveMinimum: 0, maximum: 1.0e+6}
      n_samples: {type: integer, minimum: 2, maximum: 5000000}
      horizon_fraction: {$ref: "#/definitions/positive"}
    required: [cases, gammas, pade_orders, t_end, n_samples, horizon_fraction]
  parameters:
    type: object
    additionalProperties: false
    properties:
      tables: {type: array, items: {enum: ["1", "A1"]}, minItems: 1}
      length_scale_m: {$ref: "#/definitions/positive"}
    required: [tables, length_scale_m]
  appendix_b:
    type: object
    additionalProperties: false
    properties:
      table: {enum: ["1", "A1"]}
      pluck_frequency_hz: {$ref: "#/definitions/positive"}
      paper_period_ms: {$ref: "#/definitions/positive"}
      revolutions: {$ref: "#/definitions/count"}
      free_periods: {type: number, minimum: 0, maximum: 10000}
      zone: {enum: [rising, symmetric]}
      dt_ms: {$ref: "#/definitions/positive"}
    required: [table, pluck_frequency_hz, revolutions, free_periods, zone, dt_ms]
  errata:
    type: object
    additionalProperties: false
    properties:
      rms_windows: {$ref: "#/definitions/sweep"}
      zone_cases:
        type: array
        minItems: 1
        items:
          type: array
          minItems: 2
          maxItems: 2
          prefixItems: [{$ref: "#/definitions/positive"}, {$ref: "#/definitions/count"}]
      overlap_speeds: {type: array, items: {$ref: "#/definitions/positive"}, minItems: 1}
      laplace_speed: {$ref: "#/definitions/positive"}
    required: [rms_windows, zone_cases, overlap_speeds, laplace_speed]
  claims: {type: string, minLength: 1}
  figures:   # the figure registry (config/figures.yaml)
    type: object
    additionalProperties:
      type: object
      additionalProperties: false
      properties:
        plot: {type: string, minLength: 1}
        tables: {type: object, minProperties: 1}
        options: {type: object}
      required: [plot, tables]
  design:             # beyond the paper (issue 13); self-contained, owned by plectrum.design
    $defs:
      design_revolutions: {type: integer, minimum: 1, maximum: 100000}
      design_range:
        type: array
        minItems: 2
        maxItems: 2
        items: {type: number, minimum: 0, maximum: 1.0e+6}
      design_axis:
        oneOf:
          - type: object
            additionalProperties: false
            properties:
              min: {type: number, exclusiveMinimum: 0, maximum: 1.0e+6}
              max: {type: number, exclusiveMinimum: 0, maximum: 1.0e+6}
              n: {type: integer, minimum: 1, maximum: 100000}
              log: {type: boolean}
            required: [min, max, n]
          - type: array
            minItems: 1
            items: {type: number, exclusiveMinimum: 0, maximum: 1.0e+6}
      design_axis_from_zero:
        oneOf:
          - type: object
            additionalProperties: false
            properties:
              min: {type: number, minimum: 0, maximum: 1.0e+6}
              max: {type: number, minimum: 0, maximum: 1.0e+6}
              n: {type: integer, minimum: 1, maximum: 100000}
              log: {type: boolean}
            required: [min, max, n]
          - type: array
            minItems: 1
            items: {type: number, minimum: 0, maximum: 1.0e+6}
    type: object
    additionalProperties: false
    properties:
      method: {enum: [auto, exact, rk, taylor]}
      dt_sample: {type: number, exclusiveMinimum: 0, maximum: 1}
      chunks: {type: integer, minimum: 1, maximum: 10000}
      zones:
        type: array
        minItems: 1
        maxItems: 2
        uniqueItems: true
        items: {enum: [rising, symmetric]}
      transient: {type: integer, minimum: 0, maximum: 1000}
      map:
        type: object
        additionalProperties: false
        properties:
          omega: {$ref: "#/properties/design/$defs/design_axis"}
          w_d: {$ref: "#/properties/design/$defs/design_axis"}
          revolutions: {$ref: "#/properties/design/$defs/design_revolutions"}
          check: {type: boolean}
        required: [omega, w_d, revolutions]
      paper_points:
        type: array
        items:
          type: array
          minItems: 2
          maxItems: 2
          items: {type: number, exclusiveMinimum: 0, maximum: 1000}
      load:
        type: object
        additionalProperties: false
        properties:
          rho: {$ref: "#/properties/design/$defs/design_axis"}
          theta_e: {$ref: "#/properties/design/$defs/design_axis"}
          revolutions: {$ref: "#/properties/design/$defs/design_revolutions"}
          t_single: {type: number, exclusiveMinimum: 0, maximum: 1.0e+6}
        required: [rho, theta_e, revolutions, t_single]
      si:
        type: object
        additionalProperties: false
        properties:
          table: {enum: ["1", "A1"]}
          loads_kohm: {$ref: "#/properties/design/$defs/design_axis"}
          rpm: {$ref: "#/properties/design/$defs/design_axis"}
          revolutions: {$ref: "#/properties/design/$defs/design_revolutions"}
        required: [table, loads_kohm, rpm, revolutions]
      gamma:
        type: object
        additionalProperties: false
        properties:
          gammas: {$ref: "#/properties/design/$defs/design_axis_from_zero"}
          omega: {$ref: "#/properties/design/$defs/design_axis"}
          revolutions: {$ref: "#/properties/design/$defs/design_revolutions"}
          t_single: {type: number, exclusiveMinimum: 0, maximum: 1.0e+6}
        required: [gammas, omega, revolutions, t_single]
      sensitivity:
        type: object
        additionalProperties: false
        properties:
          n_base: {type: integer, minimum: 2, maximum: 1048576}
          revolutions: {$ref: "#/properties/design/$defs/design_revolutions"}
          seed: {type: integer, minimum: 0, maximum: 4294967295}
          num_resamples: {type: integer, minimum: 1, maximum: 100000}
          conf_level: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1}
          ranges:
            type: object
            additionalProperties: false
            properties:
              eta: {$ref: "#/properties/design/$defs/design_range"}
              kappa: {$ref: "#/properties/design/$defs/design_range"}
              w_d: {$ref: "#/properties/design/$defs/design_range"}
              v_p: {$ref: "#/properties/design/$defs/design_range"}
              rho: {$ref: "#/properties/design/$defs/design_range"}
              theta_e: {$ref: "#/properties/design/$defs/design_range"}
              gamma: {$ref: "#/properties/design/$defs/design_range"}
            minProperties: 1
        required: [n_base, revolutions, seed, num_resamples, conf_level, ranges]
      optimum:
        type: object
        additionalProperties: false
        properties:
          bounds:
            type: object
            additionalProperties: false
            properties:
              omega: {$ref: "#/properties/design/$defs/design_range"}
              w_d: {$ref: "#/properties/design/$defs/design_range"}
              rho: {$ref: "#/properties/design/$defs/design_range"}
            required: [omega, w_d, rho]
          limits:
            type: object
            additionalProperties: false
            properties:
              max_contact_force: {type: number, exclusiveMinimum: 0, maximum: 1.0e+9}
              max_displacement: {type: number, exclusiveMinimum: 0, maximum: 1.0e+9}
            required: [max_contact_force, max_displacement]
          revolutions: {$ref: "#/properties/design/$defs/design_revolutions"}
          seed: {type: integer, minimum: 0, maximum: 4294967295}
          popsize: {type: integer, minimum: 1, maximum: 1000}
          maxiter: {type: integer, minimum: 0, maximum: 100000}
          polish_step: {type: number, exclusiveMinimum: 0, maximum: 0.2}
          grid:
            type: object
            additionalProperties: false
            properties:
              rel_width: {type: number, exclusiveMinimum: 0, maximum: 0.5}
              n: {type: integer, minimum: 2, maximum: 50}
            required: [rel_width, n]
        required: [bounds, limits, revolutions, seed, popsize, maxiter, polish_step, grid]
      robust:
        type: object
        additionalProperties: false
        properties:
          speed_band: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 0.5}
          band_points: {type: integer, minimum: 2, maximum: 1001}
          min_pluck_fraction: {type: number, minimum: 0, maximum: 1}
          profile_points: {type: integer, minimum: 2, maximum: 10001}
        required: [speed_band, band_points, min_pluck_fraction, profile_points]
      refine:
        type: object
        additionalProperties: false
        properties:
          factor: {type: integer, minimum: 2, maximum: 1000}
        required: [factor]
      fragile_margin: {type: number, exclusiveMinimum: 0, maximum: 1}
      device:
        type: object
        additionalProperties: false
        properties:
          rpm: {$ref: "#/properties/design/$defs/design_axis"}
          overlap_mm: {$ref: "#/properties/design/$defs/design_axis"}
          speed_band: {type: number, minimum: 0, exclusiveMaximum: 0.5}
          band_points: {type: integer, minimum: 2, maximum: 1001}
          revolutions: {$ref: "#/properties/design/$defs/design_revolutions"}
        required: [rpm, overlap_mm, speed_band, band_points, revolutions]
    required: [method, dt_sample, chunks, zones, transient, map, paper_points, load, si,
               gamma, sensitivity, optimum, robust, refine, fragile_margin, device]
  circuits:           # interface circuits (issue 23); the values are checked by plectrum.circuits
    $defs:
      circuit_axis:
        oneOf:
          - type: object
            additionalProperties: false
            properties:
              min: {type: number, exclusiveMinimum: 0, maximum: 1.0e+6}
              max: {type: number, exclusiveMinimum: 0, maximum: 1.0e+6}
              n: {type: integer, minimum: 1, maximum: 100000}
              log: {type: boolean}
            required: [min, max, n]
          - type: array
            minItems: 1
            items: {type: number, exclusiveMinimum: 0, maximum: 1.0e+6}
    type: object
    additionalProperties: false
    properties:
      method: {enum: [rk, taylor]}
      revolutions: {type: integer, minimum: 1, maximum: 100000}
      t_single: {type: number, exclusiveMinimum: 0, maximum: 1.0e+6}
      diode_drop: {type: number, minimum: 0, maximum: 1.0e+6}
      voltages: {$ref: "#/properties/circuits/$defs/circuit_axis"}
      storage:
        type: object
        additionalProperties: false
        properties:
          capacitance_ratio: {type: number, exclusiveMinimum: 0, maximum: 1.0e+12}
          load: {type: number, minimum: 0, maximum: 1.0e+6}
        required: [capacitance_ratio, load]
      sece:
        type: object
        additionalProperties: false
        properties:
          efficiency: {type: number, exclusiveMinimum: 0, maximum: 1}
        required: [efficiency]
      sshi:
        type: object
        additionalProperties: false
        properties:
          inversion: {type: number, minimum: 0, exclusiveMaximum: 1}
        required: [inversion]
      speeds:
        type: object
        additionalProperties: false
        properties:
          omega: {$ref: "#/properties/circuits/$defs/circuit_axis"}
        required: [omega]
      gain:
        type: object
        additionalProperties: false
        properties:
          omega: {$ref: "#/properties/circuits/$defs/circuit_axis"}
          w_d: {$ref: "#/properties/circuits/$defs/circuit_axis"}
        required: [omega, w_d]
      charging:
        type: object
        additionalProperties: false
        properties:
          harvester: {type: string, minLength: 1}
          capacitance_uf: {type: number, exclusiveMinimum: 0, maximum: 1.0e+9}
          target_v: {type: number, exclusiveMinimum: 0, maximum: 1.0e+6}
          passes: {type: integer, minimum: 1, maximum: 100000}
          dt_sample: {type: number, exclusiveMinimum: 0, maximum: 1.0e+3}
        required: [harvester, capacitance_uf, target_v, passes, dt_sample]
    required: [method, revolutions, t_single, diode_drop, voltages, storage, sece, sshi,
               speeds, gain, charging]
  modes:              # more than one beam mode (issue 37); counts checked against the device
    $defs:
      mode_axis:
        oneOf:
          - type: object
            additionalProperties: false
            properties:
              min: {type: number, exclusiveMinimum: 0, maximum: 1.0e+6}
              max: {type: number, exclusiveMinimum: 0, maximum: 1.0e+6}
              n: {type: integer, minimum: 1, maximum: 100000}
              log: {type: boolean}
            required: [min, max, n]
          - type: array
            minItems: 1
            items: {type: number, exclusiveMinimum: 0, maximum: 1.0e+6}
      mode_counts:
        type: array
        minItems: 1
        maxItems: 16
        uniqueItems: true
        items: {type: integer, minimum: 1, maximum: 64}
    type: object
    additionalProperties: false
    properties:
      method: {enum: [rk, taylor]}
      pluck:
        type: object
        additionalProperties: false
        properties:
          rpm: {type: number, exclusiveMinimum: 0, maximum: 1.0e+6}
          overlap_mm: {type: number, exclusiveMinimum: 0, maximum: 1.0e+4}
          window_ms: {type: number, exclusiveMinimum: 0, maximum: 1.0e+5}
          n_samples: {type: integer, minimum: 2, maximum: 1000000}
          modes: {$ref: "#/properties/modes/$defs/mode_counts"}
          t_end: {type: number, exclusiveMinimum: 0, maximum: 1.0e+6}
        required: [rpm, overlap_mm, window_ms, n_samples, modes, t_end]
      map:
        type: object
        additionalProperties: false
        properties:
          rpm: {$ref: "#/properties/modes/$defs/mode_axis"}
          overlap_mm: {$ref: "#/properties/modes/$defs/mode_axis"}
          revolutions: {type: integer, minimum: 1, maximum: 100000}
          modes: {$ref: "#/properties/modes/$defs/mode_counts"}
        required: [rpm, overlap_mm, revolutions, modes]
    required: [method, pluck, map]
  harvester: {type: string, minLength: 1}
required: [baseline, solver, single, fig2, fig3, fig4, fig5, fig6, periodic, fig7, fig8,
           error_study, parameters, appendix_b, errata, claims, harvester, modes]
