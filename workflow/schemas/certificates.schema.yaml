$schema: "https://json-schema.org/draft/2020-12/schema"
description: >
  Section `certificates` of the config: computer-assisted proofs in ball arithmetic (nofall.rigorous)
  -> results/certificates/. Each case is a periodic stick-slip orbit (proved by the intermediate value
  theorem on the stick-angle return map), a symmetric slip orbit of the frictionless pendulum (by
  time-reversal symmetry and the intermediate value theorem on q(T/2) - pi/2) or the permanent equilibria of a harmonic forcing (proved from
  the closed form in arb); negative controls (a shifted J, a grazing stop) are attempted to be refused. Units: SI; q [rad] from the horizontal, p [rad/s], a [m/s^2], t [s].
  A branch case covers a parameter interval by box certificates (each box proves the orbit for every value in it).
  Unique case names and a branch's lo < hi, min_width <= width and model value in [lo, hi] are checked in
  workflow/rules/certificates.smk when it is parsed (nofall.families.certificates.check_section).
type: object
additionalProperties: false

properties:
  precision_bits:
    type: integer
    minimum: 53
    maximum: 1024
    default: 128
    description: working precision of the arb balls [bits]
  radius:
    type: number
    exclusiveMinimum: 0
    maximum: 1.0e-4
    default: 1.0e-9
    description: half-width of the interval J of stick angles around the float fixed point [rad]
  atlas:
    type: object
    additionalProperties: false
    default: {}
    description: >
      the proved atlas -> results/certificates/atlas/: a certificate attempt at every sweep point whose
      survivor is a numerically closed periodic orbit (one job per sweep chunk). Cross-key checks (sweep
      names, a harmonic figure sweep, increasing radii) are in nofall.families.certificates.atlas_section.
    properties:
      sweeps:
        type: array
        items: {type: string}
        description: "the sweeps of sweeps.grids to attempt (default: all)"
      radii:
        type: array
        minItems: 1
        items: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1.0e-3}
        default: [1.0e-9, 1.0e-7, 1.0e-5]
        description: radii of J tried in turn for a stick-slip orbit, smallest first [rad]
      slip_radii:
        type: array
        minItems: 1
        items: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1.0e-3}
        default: [1.0e-10, 1.0e-8]
        description: radii of the box Q x P tried in turn for a slip-only orbit, smallest first [rad]
      fine_radii:
        type: array
        items: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1.0e-3}
        default: [1.0e-11]
        description: "radii of J tried in turn for a stick-slip orbit after every radius of radii failed, smallest first [rad]: a J that thin holds an orbit whose stop comes close to a tangency (may be empty)"
      budget:
        type: number
        exclusiveMinimum: 0
        default: 10.0
        description: CPU seconds one point's attempts may take; beyond it the point fails with that reason
      figure_sweep:
        type: string
        default: harmonic_w3
        description: the harmonic sweep the atlas figure draws
  cases:
    type: array
    minItems: 1
    default:
      - {name: stick_slip, kind: periodic, mu: 0.5, forcing: {family: harmonic, amplitude: 8.0, omega: 3.0}, q0: 1.4435, p0: 0.0, t0: 0.1875, period: 1}
    items:
      type: object
      additionalProperties: false
      required: [name, kind, mu, forcing]
      properties:
        name: {type: string, pattern: "^[a-z][a-z0-9_]*\\Z", description: "file name and numbers.json prefix (lower-case letters and digits)"}
        kind: {enum: [periodic, symmetric, equilibria, enclosure, branch], description: "what is to be proved (symmetric: a slip orbit of mu = 0 under A sin(omega t), by time-reversal symmetry; enclosure: the validated enclosure of one start over [t0, t1], after its float run survives, a negative control; branch: the periodic stick-slip orbit for every value of param in [lo, hi], by box certificates, nofall.rigorous.certify_branch)"}
        mu: {$ref: "config.schema.yaml#/$defs/friction"}
        law: {$ref: "friction.schema.yaml#/$defs/law", description: "periodic: a Stribeck/viscous law proved under its own law (its mu_s equals mu)"}
        forcing: {$ref: "config.schema.yaml#/$defs/forcing"}
        q0: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 3.141592653589793, description: "periodic, branch: approximate stick angle at t0 [rad] (branch: of the model's own value of param)"}
        p0: {type: number, description: "periodic: p at t0 [rad/s] (only 0, stick-slip, is certified; default 0); symmetric: approximate p at t = 0, q = pi/2 [rad/s]"}
        t0: {type: number, default: 0.0, description: "periodic, branch: a time inside the stick phase [s]"}
        period: {type: integer, minimum: 1, maximum: 10, default: 1, description: "periodic, branch: number of forcing periods 2 pi / omega"}
        param: {enum: [mu, amplitude], description: "branch: the parameter boxed (amplitude: of a harmonic forcing)"}
        lo: {type: string, pattern: "^[0-9]+(\\.[0-9]+)?\\Z", description: "branch: lower end of the parameter interval, a decimal string (< hi; the model's own value lies in [lo, hi])"}
        hi: {type: string, pattern: "^[0-9]+(\\.[0-9]+)?\\Z", description: "branch: upper end of the parameter interval, a decimal string"}
        width: {type: string, pattern: "^[0-9]+(\\.[0-9]+)?\\Z", description: "branch: width of a box, a decimal string (default \"0.0001\")"}
        min_width: {type: string, pattern: "^[0-9]+(\\.[0-9]+)?\\Z", description: "branch: a failing box is halved while at least this wide (decimal string, <= width; default \"0.00001\"); below it, a gap"}
        t1: {type: number, description: "enclosure: end time [s], > t0"}
        shift: {type: number, description: "periodic: J is centred shift radii beside the float fixed point (a negative control for |shift| > 1; default 0)"}
        negative_control: {type: boolean, default: false, description: "the case is built to be refused; numbers.json counts controls by the stage that refused them"}
      allOf:
        - if: {properties: {kind: {const: periodic}}}
          then: {required: [q0, t0]}
        - if: {properties: {kind: {const: symmetric}}}
          then: {required: [p0]}
        - if: {properties: {kind: {const: enclosure}}}
          then: {required: [q0, p0, t0, t1]}
        - if: {properties: {kind: {const: branch}}}
          then: {required: [q0, t0, param, lo, hi]}
