$schema: "https://json-schema.org/draft/2020-12/schema"
description: plectrum replication config
type: object
definitions:
  positive: {type: number, exclusiveMinimum: 0}
  sweep:
    type: object
    properties:
      min: {$ref: "#/definitions/positive"}
      max: {$ref: "#/definitions/positive"}
      n: {type: integer, minimum: 2}
    required: [min, max, n]
  periodic_case:
    type: object
    properties:
      omega: {$ref: "#/definitions/positive"}
      revolutions: {type: integer, minimum: 1}
    required: [omega, revolutions]
properties:
  baseline:
    type: object
    properties:
      eta: {type: number, minimum: 0}
      gamma: {type: number}
      kappa: {$ref: "#/definitions/positive"}
      R: {$ref: "#/definitions/positive"}
      omega: {$ref: "#/definitions/positive"}
      phi0: {type: number, default: 0.0}
      w_d: {$ref: "#/definitions/positive"}
      rho: {$ref: "#/definitions/positive"}
      theta_e: {$ref: "#/definitions/positive"}
    required: [eta, gamma, kappa, R, omega, w_d, rho, theta_e]
    additionalProperties: false
  solver:
    type: object
    properties:
      rtol: {$ref: "#/definitions/positive", default: 1.0e-10}
      atol: {$ref: "#/definitions/positive", default: 1.0e-12}
  single:
    type: object
    properties:
      t_end: {$ref: "#/definitions/positive"}
      n_samples: {type: integer, minimum: 2}
      vary: {enum: [omega, radius], default: omega}
    required: [t_end, n_samples]
  fig2:
    type: object
    properties:
      w_d: {$ref: "#/definitions/positive"}
      gamma: {type: number}
      speed: {$ref: "#/definitions/positive"}
      t_end: {$ref: "#/definitions/positive"}
    required: [w_d, gamma, speed, t_end]
  fig3:
    type: object
    properties:
      axis: {enum: [speed, w_d], default: speed}
      speeds: {type: array, items: {$ref: "#/definitions/positive"}, minItems: 1}
      sweep: {$ref: "#/definitions/sweep"}
    required: [speeds, sweep]
  fig4:
    type: object
    properties:
      points: {type: array, items: {type: integer, minimum: 0}, minItems: 1}
    required: [points]
  fig5:
    type: object
    properties:
      axis: {enum: [speed, w_d], default: w_d}
      overlaps: {type: array, items: {$ref: "#/definitions/positive"}, minItems: 1}
      sweep: {$ref: "#/definitions/sweep"}
    required: [overlaps, sweep]
  fig6:
    type: object
    properties:
      points: {type: array, items: {type: integer, minimum: 0}, minItems: 1}
    required: [points]
  periodic:
    type: object
    properties:
      zone: {enum: [rising, symmetric], default: rising}
      dt_sample: {$ref: "#/definitions/positive", default: 0.05}
  fig7:
    type: object
    properties:
      a: {$ref: "#/definitions/periodic_case"}
      b: {$ref: "#/definitions/periodic_case"}
    required: [a, b]
  fig8: {$ref: "#/definitions/periodic_case"}
  error_study:
    type: object
    properties:
      cases:
        type: object
        additionalProperties:
          type: object
          properties:
            w_d: {$ref: "#/definitions/positive"}
            speed: {$ref: "#/definitions/positive"}
          required: [w_d, speed]
      gammas: {type: array, items: {type: number, minimum: 0}, minItems: 1}
      pade_orders: {type: array, items: {type: integer, minimum: 1}, minItems: 1}
      t_end: {$ref: "#/definitions/positive"}
      n_samples: {type: integer, minimum: 2}
      horizon_fraction: {$ref: "#/definitions/positive"}
    required: [cases, gammas, pade_orders, t_end, n_samples, horizon_fraction]
  parameters:
    type: object
    properties:
      tables: {type: array, items: {enum: ["1", "A1"]}, minItems: 1}
      length_scale_m: {$ref: "#/definitions/positive"}
    required: [tables, length_scale_m]
  appendix_b:
    type: object
    properties:
      table: {enum: ["1", "A1"]}
      pluck_frequency_hz: {$ref: "#/definitions/positive"}
      paper_period_ms: {$ref: "#/definitions/positive"}
      revolutions: {type: integer, minimum: 1}
      free_periods: {type: number, minimum: 0}
      zone: {enum: [rising, symmetric]}
      dt_ms: {$ref: "#/definitions/positive"}
    required: [table, pluck_frequency_hz, revolutions, free_periods, zone, dt_ms]
  errata:
    type: object
    properties:
      rms_windows: {$ref: "#/definitions/sweep"}
      zone_cases: {type: array, items: {type: array, minItems: 2, maxItems: 2}}
      overlap_speeds: {type: array, items: {$ref: "#/definitions/positive"}}
      laplace_speed: {$ref: "#/definitions/positive"}
    required: [rms_windows, zone_cases, overlap_speeds, laplace_speed]
  claims: {type: string}
  figures:   # the figure registry (config/figures.yaml)
    type: object
    additionalProperties:
      type: object
      properties:
        plot: {type: string}
        tables: {type: object, minProperties: 1}
        options: {type: object}
      required: [plot, tables]
required: [baseline, solver, single, fig2, fig3, fig4, fig5, fig6, periodic, fig7, fig8,
           error_study, parameters, appendix_b, errata, claims]
