$schema: "https://json-schema.org/draft/2020-12/schema"
description: >
  The spherical pendulum's validation (docs/sphere.md §6) -> results/sphere/validation/.
  Units: SI; angles [rad] (theta the polar angle from the upright, phi the azimuth), v = du/dt [1/s],
  t [s], pivot acceleration a [m/s^2]. Every item has its own friction coefficient mu.
type: object
additionalProperties: false

$defs:
  mu: {type: number, minimum: 0, maximum: 2, description: "Coulomb friction coefficient (0..2)"}
  rtol: {$ref: "config.schema.yaml#/$defs/tolerance"}
  theta: {type: number, exclusiveMinimum: 0, maximum: 1.5, description: "polar angle from the upright [rad], in (0, 1.5]"}
  phi: {type: number, minimum: -3.1416, maximum: 3.1416, description: "azimuth [rad], in [-pi, pi]"}
  horizon: {type: number, exclusiveMinimum: 0, maximum: 100, description: "end time [s], in (0, 100]"}
  amplitude: {type: number, exclusiveMinimum: 0, maximum: 100, description: "circular forcing amplitude A [m/s^2]"}
  omega: {type: number, exclusiveMinimum: 0, maximum: 100, description: "circular forcing frequency [rad/s]"}
  planar_case:
    type: object
    additionalProperties: false
    required: [name, q0, p0, amplitude, omega, mu]
    properties:
      name: {type: string, pattern: "^[A-Za-z0-9_]+\\Z"}
      q0: {$ref: "config.schema.yaml#/$defs/angle"}
      p0: {$ref: "config.schema.yaml#/$defs/velocity"}
      amplitude: {type: number, minimum: 0, maximum: 100, description: "a = amplitude sin(omega t) [m/s^2]"}
      omega: {$ref: "#/$defs/omega"}
      mu: {$ref: "#/$defs/mu"}

properties:
  seed: {type: integer, minimum: 0, default: 20261222, description: "seed of the cap starts, the Lipschitz pairs and the figure's start"}
  figure_t1: {$ref: "#/$defs/horizon", default: 5.0, description: "horizon of the figure's random rest start [s]"}
  planar_limit:
    type: object
    additionalProperties: false
    default: {}
    properties:
      t1: {$ref: "#/$defs/horizon", default: 20.0}
      rtol: {$ref: "#/$defs/rtol", default: 1.0e-12}
      atol: {$ref: "#/$defs/rtol", default: 1.0e-15}
      cases:
        type: array
        minItems: 1
        items: {$ref: "#/$defs/planar_case"}
        default:
          - {name: stick_release, q0: 1.2, p0: 0.5, amplitude: 5.0, omega: 3.0, mu: 0.3}
          - {name: release_exit, q0: 1.4, p0: 0.0, amplitude: 3.0, omega: 3.0, mu: 0.35}
          - {name: upright, q0: 1.5707963267948966, p0: 0.0, amplitude: 14.0, omega: 7.0, mu: 0.1}
          - {name: cross, q0: 1.9, p0: -1.0, amplitude: 9.0, omega: 5.0, mu: 0.2}
  conservation:
    type: object
    additionalProperties: false
    default: {}
    properties:
      theta: {$ref: "#/$defs/theta", default: 0.4}
      phi: {$ref: "#/$defs/phi", default: 0.3}
      swirl: {type: number, minimum: -10, maximum: 10, default: 1.5, description: "azimuthal speed factor [1/s]"}
      tilt: {type: number, minimum: -10, maximum: 10, default: 0.3, description: "polar speed factor [1/s]"}
      t1: {$ref: "#/$defs/horizon", default: 20.0}
      rtol: {$ref: "#/$defs/rtol", default: 1.0e-12}
      atol: {$ref: "#/$defs/rtol", default: 1.0e-15}
  stick_caps:
    type: object
    additionalProperties: false
    default: {}
    properties:
      mu: {$ref: "#/$defs/mu", default: 0.4}
      a: {type: array, minItems: 2, maxItems: 2, items: {type: number, minimum: -20, maximum: 20}, default: [1.5, -2.0],
          description: "constant (a_x, a_y) [m/s^2]"}
      n_starts: {type: integer, minimum: 1, maximum: 100000, default: 40}
      theta_max: {$ref: "#/$defs/theta", default: 0.9}
      rim_skip: {type: number, minimum: 0, maximum: 0.5, default: 0.02, description: "starts this close to the rim [rad] are skipped"}
      t1: {$ref: "#/$defs/horizon", default: 0.05}
      rtol: {$ref: "#/$defs/rtol", default: 1.0e-10}
  cones:
    type: object
    additionalProperties: false
    default: {}
    properties:
      mu: {$ref: "#/$defs/mu", default: 0.3}
      amplitude: {$ref: "#/$defs/amplitude", default: 8.0}
      omega: {$ref: "#/$defs/omega", default: 3.0}
      periods: {type: integer, minimum: 1, maximum: 10, default: 3}
      rtol: {$ref: "#/$defs/rtol", default: 1.0e-12}
      atol: {$ref: "#/$defs/rtol", default: 1.0e-15}
  symmetry:
    type: object
    additionalProperties: false
    default: {}
    properties:
      mu: {$ref: "#/$defs/mu", default: 0.5}
      amplitude: {$ref: "#/$defs/amplitude", default: 8.0}
      omega: {$ref: "#/$defs/omega", default: 3.0}
      theta: {$ref: "#/$defs/theta", default: 0.3}
      phi: {$ref: "#/$defs/phi", default: 0.2}
      alphas: {type: array, minItems: 1, items: {type: number, minimum: -7, maximum: 7}, default: [0.7, 2.5]}
      t1: {$ref: "#/$defs/horizon", default: 5.0}
      rtol: {$ref: "#/$defs/rtol", default: 1.0e-12}
      atol: {$ref: "#/$defs/rtol", default: 1.0e-15}
  regularized:
    type: object
    additionalProperties: false
    default: {}
    properties:
      mu: {$ref: "#/$defs/mu", default: 0.5}
      amplitude: {$ref: "#/$defs/amplitude", default: 8.0}
      omega: {$ref: "#/$defs/omega", default: 3.0}
      theta: {$ref: "#/$defs/theta", default: 0.3}
      phi: {$ref: "#/$defs/phi", default: 0.2}
      eps: {type: array, minItems: 2, uniqueItems: true, items: {type: number, exclusiveMinimum: 0, maximum: 1},
            default: [1.0e-2, 1.0e-3, 1.0e-4], description: "regularisation eps [1/s]"}
      t1: {$ref: "#/$defs/horizon", default: 0.8}
      rtol: {$ref: "#/$defs/rtol", default: 1.0e-10}
      atol: {$ref: "#/$defs/rtol", default: 1.0e-13}
  work_precision:
    type: object
    additionalProperties: false
    default: {}
    properties:
      mu: {$ref: "#/$defs/mu", default: 0.5}
      amplitude: {$ref: "#/$defs/amplitude", default: 8.0}
      omega: {$ref: "#/$defs/omega", default: 3.0}
      theta: {$ref: "#/$defs/theta", default: 0.3}
      phi: {$ref: "#/$defs/phi", default: 0.2}
      t1: {$ref: "#/$defs/horizon", default: 0.8}
      event_rtols: {type: array, minItems: 2, uniqueItems: true, items: {type: number, minimum: 1.0e-12, maximum: 1.0e-3},
                    default: [1.0e-5, 1.0e-6, 1.0e-7, 1.0e-8, 1.0e-9, 1.0e-10, 1.0e-11]}
      regularized_rtols: {type: array, minItems: 2, uniqueItems: true, items: {type: number, minimum: 1.0e-10, maximum: 1.0e-2},
                          default: [1.0e-4, 1.0e-5, 1.0e-6, 1.0e-7]}
      eps: {type: number, exclusiveMinimum: 0, maximum: 1, default: 1.0e-3}
  lipschitz:
    type: object
    additionalProperties: false
    default: {}
    properties:
      mu: {$ref: "#/$defs/mu", default: 0.5}
      amplitude: {$ref: "#/$defs/amplitude", default: 8.0}
      omega: {$ref: "#/$defs/omega", default: 3.0}
      v_max: {type: number, exclusiveMinimum: 0, maximum: 100, default: 3.0, description: "largest |v| [1/s] of the bound"}
      n_pairs: {type: integer, minimum: 1, maximum: 1000000, default: 2000, description: "pairs per region"}
      regions:
        type: object
        minProperties: 1
        propertyNames: {pattern: "^[a-z][a-z_]*\\Z"}
        additionalProperties: {type: array, minItems: 2, maxItems: 2, items: {type: number}}
        default: {near_rest: [1.0e-9, 1.0e-3], moving: [0.1, 3.0]}
        description: "region name -> [lo, hi] range of |v1| [1/s]"
  eps_delta:
    type: object
    additionalProperties: false
    default: {}
    properties:
      mu: {$ref: "#/$defs/mu", default: 0.5}
      theta: {$ref: "#/$defs/theta", default: 0.3}
      phi: {$ref: "#/$defs/phi", default: 0.0}
      speed: {type: number, exclusiveMinimum: 0, maximum: 10, default: 0.5, description: "|v0| towards the upright [1/s]"}
      t1: {$ref: "#/$defs/horizon", default: 2.0}
      deltas: {type: array, minItems: 2, uniqueItems: true, items: {type: number, exclusiveMinimum: 0},
               default: [1.0e-2, 1.0e-4, 1.0e-6, 1.0e-8]}
      rtol: {$ref: "#/$defs/rtol", default: 1.0e-12}
  wazewski:
    type: object
    additionalProperties: false
    default: {}
    description: "Ważewski's winding subdivision of the disk of rest starts (docs/sphere.md §9), one run per case"
    properties:
      t1: {$ref: "#/$defs/horizon", default: 8.0, description: "horizon of every rest start [s]"}
      t1_max: {$ref: "#/$defs/horizon", default: 16.0, description: "latest horizon the subdivision may rise to [s], >= t1"}
      tol: {type: number, minimum: 1.0e-14, maximum: 1, default: 1.0e-10, description: "final cell size in (x, y)"}
      rtol: {$ref: "#/$defs/rtol", default: 1.0e-12}
      n_edge: {type: integer, minimum: 2, maximum: 64, default: 4, description: "initial samples per cell edge"}
      map_n: {type: integer, minimum: 3, maximum: 1001, default: 121, description: "exit-map grid points per axis over [-1, 1]"}
      map_rtol: {$ref: "#/$defs/rtol", default: 1.0e-10}
      cases:
        type: array
        minItems: 1
        items:
          type: object
          additionalProperties: false
          required: [name, forcing, mu, amplitude, omega]
          properties:
            name: {type: string, pattern: "^[a-z][a-z0-9_]*\\Z", description: "lower-case letters, digits, _ (a numbers.json key part)"}
            forcing: {enum: [linear, circular], description: "a = A sin(wt) e_x, or a = A (cos wt, sin wt, 0)"}
            mu: {$ref: "#/$defs/mu"}
            amplitude: {$ref: "#/$defs/amplitude"}
            omega: {$ref: "#/$defs/omega"}
        default:
          - {name: linear, forcing: linear, mu: 0.5, amplitude: 8.0, omega: 3.0}
          - {name: circular, forcing: circular, mu: 0.3, amplitude: 8.0, omega: 3.0}
  never_fall:
    type: object
    additionalProperties: false
    default: {}
    description: "rest or a proved cone under circular forcing at A = ratio mu g (docs/sphere.md §10)"
    properties:
      mu: {$ref: "#/$defs/mu", default: 0.3}
      omega: {$ref: "#/$defs/omega", default: 3.0}
      ratios: {type: array, minItems: 1, uniqueItems: true, items: {type: number, exclusiveMinimum: 0, maximum: 30},
               default: [0.5, 0.9, 0.99, 1.01, 1.1, 1.5, 2.0, 2.72], description: "A / (mu g); 1 itself is the tangency"}
      n_phi: {type: integer, minimum: 4, maximum: 10000, default: 73, description: "azimuths of the linear forcing's rest check"}
      rtol: {$ref: "#/$defs/rtol", default: 1.0e-12}
  sweeps:
    type: object
    additionalProperties: false
    default: {}
    description: "the winding subdivision over a (mu, A/g) grid, one chunk per (forcing, mu) (docs/sphere.md §12)"
    properties:
      omega: {$ref: "#/$defs/omega", default: 3.0}
      forcings: {type: array, minItems: 1, uniqueItems: true, items: {enum: [linear, circular]},
                 default: [linear, circular], description: "a = A sin(wt) e_x, or a = A (cos wt, sin wt, 0)"}
      mus: {type: array, minItems: 1, uniqueItems: true, items: {$ref: "#/$defs/mu"}, default: [0.1, 0.3, 0.5, 0.8]}
      ratios: {type: array, minItems: 1, uniqueItems: true, items: {type: number, exclusiveMinimum: 0, maximum: 10},
               default: [0.2, 0.6, 1.0, 1.4], description: "A / g"}
      t1: {$ref: "#/$defs/horizon", default: 8.0, description: "horizon of the subdivision's rest starts [s]"}
      t1_max: {$ref: "#/$defs/horizon", default: 16.0, description: "latest horizon the subdivision may rise to [s], >= t1"}
      tol: {type: number, minimum: 1.0e-14, maximum: 1, default: 1.0e-10, description: "final cell size in (x, y)"}
      rtol: {$ref: "#/$defs/rtol", default: 1.0e-12}
      n_edge: {type: integer, minimum: 2, maximum: 64, default: 4, description: "initial samples per cell edge"}
      horizons: {type: array, minItems: 1, uniqueItems: true, items: {$ref: "#/$defs/horizon"}, default: [20.0, 40.0, 80.0],
                 description: "horizons [s] of the located start's check run, each > t1_max"}
