# Scientific parameters of every result (threads, cores and paths: command line or workflow/profiles/).
# Validated against workflow/schemas/config.schema.yaml, which documents each key, its unit and its
# range, and fills in defaults. SI units; q [rad] from the horizontal (pi/2 upright), p = dq/dt [rad/s].

pendulum:
  l: 1.0    # rod length [m]
  g: 9.81   # gravity [m/s^2]

validation:
  seed: 20240607

  # Every solver against the constant-a closed form (nofall.analytic); runs stop at an exit.
  orbit:
    settings: {event: 1.0e-12, reference: 1.0e-12, timestep: 1.0e-4, regularized: 1.0e-5}
    regularized_tol: 1.0e-10
    cases:
      # stops at q ~ 1.27 inside the stick band |cot q| <= mu and stays stuck
      - {name: stop_and_stick, mu: 0.5, a: 0.0, q0: 1.2, p0: 1.0, t1: 2.0}
      # stops below the band, reverses (cross), N changes sign while falling, exits through q = 0
      - {name: reversal, mu: 0.2, a: 0.0, q0: 1.0, p0: 1.5, t1: 1.5}
      # fast start (l p^2 > N0): N < 0, then > 0, then < 0 again; passes the top, exits through q = pi
      - {name: normal_flip, mu: 0.3, a: 1.0, q0: 0.4, p0: 4.0, t1: 1.5}
      # mu |a| >= g: the rod lying flat at q = 0 is held by friction
      - {name: flat_stick, mu: 0.6, a: -20.0, q0: 0.0, p0: 0.0, t1: 1.0}
      # mu |a| >= g: slides toward q = 0 and is stopped by friction just above it
      - {name: near_flat_stick, mu: 0.6, a: -20.0, q0: 0.05, p0: -0.3, t1: 1.0}

  # Error of (q, p)(t1) vs right-hand-side evaluations and wall time; observed orders.
  work_precision:
    ladders:
      event: [1.0e-4, 1.0e-5, 1.0e-6, 1.0e-7, 1.0e-8, 1.0e-9, 1.0e-10, 1.0e-11, 1.0e-12]
      reference: [1.0e-4, 1.0e-5, 1.0e-6, 1.0e-7, 1.0e-8, 1.0e-9, 1.0e-10, 1.0e-11, 1.0e-12]
      timestep: [1.0e-2, 3.0e-3, 1.0e-3, 3.0e-4, 1.0e-4, 3.0e-5, 1.0e-5]
      regularized: [1.0e-2, 3.0e-3, 1.0e-3, 3.0e-4, 1.0e-4, 3.0e-5, 1.0e-5]
    regularized_tol: 1.0e-10
    reference_tol: 1.0e-13
    fit_floor: 1.0e-12
    fit_max_tol: 1.0e-6
    timing_repeats: 3
    # (a) reversal then a sign change of N, ending in slip before the exit: against the closed form
    constant: {name: constant, mu: 0.2, a: 0.0, q0: 1.0, p0: 1.5, t1: 1.0}
    # (b) harmonic forcing, five stick-release cycles, still inside (0, pi) at t1: against a tight run
    forced:
      mu: 1.0
      forcing: {family: harmonic, amplitude: 9.0, omega: 8.0}
      q0: 1.686
      p0: 0.0
      t1: 4.0

  # Energy E = p^2/2 + (g sin q + a cos q)/l under constant a (runs continue through the horizontal).
  energy:
    conservative: {a: 1.0, q0: 1.0, p0: 0.0, t1: 10.0}
    dissipative: {mu: 0.2, a: 1.0, q0: 1.0, p0: 3.0, t1: 10.0}
    ladders:
      event: [1.0e-6, 1.0e-8, 1.0e-10, 1.0e-12]
      reference: [1.0e-6, 1.0e-8, 1.0e-10, 1.0e-12]
      timestep: [1.0e-3, 1.0e-4, 1.0e-5]
      regularized: [1.0e-3, 1.0e-4, 1.0e-5]
    regularized_tol: 1.0e-10

  # The paper's a-priori bound: p^2 > p*^2 = (g + max|a|)(1 + 1/mu)/l  =>  -sign(p) dp/dt > 0.
  apriori:
    n_samples: 200000
    n_plot: 2000
    p_factor: 3.0
    cases:
      - {name: harmonic, mu: 0.5, forcing: {family: harmonic, amplitude: 3.0, omega: 2.0}}
      - {name: low_friction, mu: 0.05, forcing: {family: harmonic, amplitude: 9.0, omega: 8.0}}
      - {name: random_smooth, mu: 1.0, forcing: {family: random_smooth, amplitude: 12.0, max_omega: 10.0, n_modes: 8, seed: 3}}
      - {name: constant, mu: 0.3, forcing: {family: constant, a: -20.0}}

# >>> uniqueness (workflow/schemas/uniqueness.schema.yaml)
# <<< uniqueness

# >>> continuity (workflow/schemas/continuity.schema.yaml)
# <<< continuity

# >>> wazewski (workflow/schemas/wazewski.schema.yaml)
# <<< wazewski

# >>> sweeps (workflow/schemas/sweeps.schema.yaml)
# <<< sweeps

# >>> equilibria (workflow/schemas/equilibria.schema.yaml)
# <<< equilibria

# >>> paper (workflow/schemas/paper.schema.yaml)
# <<< paper
