# Scientific parameters of every result (threads, cores and paths: command line or workflow/profiles/).
# Validated against workflow/schemas/config.schema.yaml, which documents each key, its unit and its
# range, and fills in defaults. SI units; q [rad] from the horizontal (pi/2 upright), p = dq/dt [rad/s].

# Where this config writes every output, and its name in the archive's file name
# (results/archive/nofall-results-full-<version>.tar.gz); config/quick.yaml sets its own.
results_dir: results
name: full

pendulum:
  l: 1.0    # rod length [m]
  g: 9.81   # gravity [m/s^2]

validation:
  seed: 20240607

  # Every solver against the constant-a closed form (nofall.core.analytic); runs stop at an exit.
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

  # Siconos (INRIA) cross-check: Moreau-Jean + relay in two forms against the event solver, run by
  # /usr/bin/python3 (Debian python3-siconos). Cases: the orbit arcs above plus forced stick-slip.
  siconos:
    h: [1.0e-3, 1.0e-4, 1.0e-5]
    forms: [linear, nonlinear]
    # The nonlinear form (N implicit, 5-8x the linear form's cost) where N changes sign, the kink of |N|
    # its Newton loop must cross: on reversal it is also the worst ladder (the smallest order, the largest
    # extrapolated difference). On the other cases N keeps its sign (|N| >= 4 m/s^2 along the event
    # solution) and the two forms differ only in where N is evaluated: the linear form alone decides.
    nonlinear_cases: [reversal, normal_flip, stick_release_exit]
    orbit_cases: all
    cases:
      # slides up, stops inside the stick band and stays stuck to t1 (released only at t ~ 1.88)
      - {name: forced_stop_stick, mu: 0.5, forcing: {family: harmonic, amplitude: 3.0, omega: 2.0}, q0: 1.0, p0: 2.0, t1: 1.5}
      # stops, sticks, is released by the forcing, N changes sign, exits through q = pi
      - {name: stick_release_exit, mu: 0.3, forcing: {family: harmonic, amplitude: 6.0, omega: 2.0}, q0: 1.6, p0: -1.0, t1: 2.0}
      # A = 2 < mu g: stops inside the set of permanent equilibria [1.308, 1.833] and stays for all t
      - {name: permanent_stick, mu: 0.5, forcing: {family: harmonic, amplitude: 2.0, omega: 3.0}, q0: 1.35, p0: 1.0, t1: 3.0}
      # near the moving survivor of the wazewski family (mu = 0.5, 8 sin 3t; shot along p = q - pi/2):
      # three stick-release cycles of that orbit
      - {name: orbit_piece, mu: 0.5, forcing: {family: harmonic, amplitude: 8.0, omega: 3.0}, q0: 1.445523057739, p0: -0.125273269055, t1: 2.5}
      # released from rest, then four stick-release episodes
      - {name: four_stick_chain, mu: 1.0, forcing: {family: harmonic, amplitude: 9.0, omega: 8.0}, q0: 1.686, p0: 0.0, t1: 3.0}

# >>> uniqueness (workflow/schemas/uniqueness.schema.yaml)
uniqueness:
  seed: 20240611
  # Inequality (4) sampled on G: pairs on one side of p = 0 and straddling it, max rho per |x - y| bin.
  rho:
    domain: {q: [0.0, 3.141592653589793], p: [-4.0, 4.0], t: [0.0, 10.0]}
    mus: [0.0, 0.1, 0.5, 1.5]
    forcings:
      - {name: constant, forcing: {family: constant, a: 2.0}}
      - {name: harmonic, forcing: {family: harmonic, amplitude: 5.0, omega: 3.0}}
    control_mu: -0.5     # anti-friction: must violate (4)
    r_min: 1.0e-9
    r_max: 1.0
    n_bins: 18
    n_pairs: 20000       # per bin, kind and parameter set
    r_fit_max: 1.0e-3
  transversality: {n_q: 400, n_t: 400}
  # One solution, many solvers: sup-norm distance to the tightest event run on [0, t1].
  solvers:
    ladders:
      event: [1.0e-4, 1.0e-6, 1.0e-8, 1.0e-10, 1.0e-12]
      timestep: [1.0e-3, 3.0e-4, 1.0e-4, 3.0e-5, 1.0e-5]
      regularized: [1.0e-3, 1.0e-4, 1.0e-5]
    regularized_tol: 1.0e-9
    dense_step: 5.0e-4
    fit_floor: 1.0e-10
    states:
      - {name: stop_and_stick, mu: 0.5, forcing: {family: constant, a: 0.0}, q0: 1.2, p0: 1.0, t1: 2.0}
      - {name: reversal, mu: 0.2, forcing: {family: constant, a: 0.0}, q0: 1.0, p0: 1.5, t1: 1.5}
      - {name: normal_flip, mu: 0.3, forcing: {family: constant, a: 1.0}, q0: 0.4, p0: 4.0, t1: 1.5}
      - {name: stick_slip, mu: 1.0, forcing: {family: harmonic, amplitude: 9.0, omega: 8.0}, q0: 1.686, p0: 0.0, t1: 3.0}
      - {name: release_exit, mu: 0.5, forcing: {family: harmonic, amplitude: 6.0, omega: 3.0}, q0: 1.3, p0: 0.0, t1: 3.0}
      - {name: forced_exit, mu: 0.1, forcing: {family: harmonic, amplitude: 3.0, omega: 2.0}, q0: 1.5, p0: 0.5, t1: 3.0}
      - {name: falls_left, mu: 0.3, forcing: {family: constant, a: 0.0}, q0: 1.0, p0: -1.0, t1: 2.0}
      - {name: near_flat, mu: 0.6, forcing: {family: constant, a: -20.0}, q0: 0.05, p0: -0.3, t1: 1.0}
      - {name: random_stick_slip, mu: 0.8, forcing: {family: random_smooth, amplitude: 12.0, max_omega: 10.0, n_modes: 8, seed: 3}, q0: 1.5, p0: 0.0, t1: 3.0}
  # Backward non-uniqueness: A = (q_a, p_a) and B = (q_b, p_b), p_b solved for, stick at the same q*.
  backward: {mu: 0.5, a: 0.0, q_a: 1.2, p_a: 1.0, q_b: 1.9, t1: 2.0}
# <<< uniqueness

# >>> continuity (workflow/schemas/continuity.schema.yaml)
continuity:
  seed: 20240612
  # eps(delta) = sup |x_delta - x| on the common interval; q0, p0 and t0 moved by delta.
  eps_delta:
    deltas: [1.0e-1, 1.0e-2, 1.0e-3, 1.0e-4, 1.0e-5, 1.0e-6, 1.0e-7, 1.0e-8, 1.0e-9, 1.0e-10]
    directions: [q0, p0, t0]
    rtol: 1.0e-12
    dense_step: 5.0e-4
    fit_floor: 1.0e-11
    fit_max_delta: 1.0e-3
    states:
      - {name: smooth_slip, mu: 0.1, forcing: {family: constant, a: 0.0}, q0: 0.8, p0: 2.5, t0: 0.0, t1: 0.6}
      - {name: stick_slip, mu: 1.0, forcing: {family: harmonic, amplitude: 9.0, omega: 8.0}, q0: 1.686, p0: 0.0, t0: 0.0, t1: 4.0}
      - {name: exit, mu: 0.2, forcing: {family: constant, a: 0.0}, q0: 1.0, p0: 1.5, t0: 0.0, t1: 1.5}
      # degenerate states, perturbed to both sides: at rest on the edge pi/2 + atan(mu) of the stick band
      # (inside it sticks, outside it slides off), and at rest on the edge pi/2 - atan(A/g) + atan(mu) of
      # the permanent stick set, where the stick margin touches 0 at the crest of a (a tangential release)
      - {name: edge_stop, mu: 0.5, forcing: {family: constant, a: 0.0}, q0: 2.0344439357957027, p0: 0.0, t0: 0.0, t1: 2.0,
         directions: [q0, -q0, p0, -p0]}
      - {name: tangential_release, mu: 0.5, forcing: {family: harmonic, amplitude: 3.0, omega: 4.0}, q0: 1.737665062715306,
         p0: 0.0, t0: 0.0, t1: 2.0, directions: [q0, -q0]}
  # Exit time and side along p = slope (q - pi/2) at t0, with the jumps located by bisection.
  exit_map:
    n_grid: 2001
    jump_tol: 0.05
    refine_steps: 30
    rtol: 1.0e-10
    cases:
      - {name: survivors, mu: 0.3, forcing: {family: harmonic, amplitude: 3.0, omega: 2.0}, slope: 1.0, t0: 0.0, horizon: 10.0}
      - {name: strong_forcing, mu: 0.5, forcing: {family: harmonic, amplitude: 12.0, omega: 4.0}, slope: 1.0, t0: 0.0, horizon: 10.0}
      - {name: steep_curve, mu: 0.2, forcing: {family: harmonic, amplitude: 8.0, omega: 5.0}, slope: 2.0, t0: 0.0, horizon: 10.0}
# <<< continuity

# >>> wazewski (workflow/schemas/wazewski.schema.yaml)
# Ważewski shooting along p = slope (q - pi/2) + offset: survivors of named cases and of a family of
# disjoint parallel lines, bisection to a 1e-12 bracket, refreshed up to the 20 s horizon.
wazewski:
  seed: 20240612
  t0: 0.0
  horizon: 20.0          # [s]
  tol: 1.0e-12           # bracket width in s [rad]
  rtol: 1.0e-12
  atol: 1.0e-14
  n_grid: 513            # first scan of s (also the survival-fraction grid)
  k: 15                  # points per multisection round
  max_refresh: 20
  refresh_separation: 1.0e-6
  map_points: 801
  cases:
    # A = 2 < mu g: a whole interval of starts is held by friction (permanent equilibria exist)
    - {name: held, label: "held: $\\mu=0.5$, $A=2$", mu: 0.5, forcing: {family: harmonic, amplitude: 2.0, omega: 3.0}}
    # A = 8 > mu g: no equilibrium for all t; one unstable moving survivor
    - {name: moving, label: "moving: $\\mu=0.5$, $A=8$", mu: 0.5, forcing: {family: harmonic, amplitude: 8.0, omega: 3.0}}
    # no friction: Proposition 1 alone
    - {name: frictionless, label: "$\\mu=0$, $A=3$", mu: 0.0, forcing: {family: harmonic, amplitude: 3.0, omega: 3.0}}
  families:
    - {name: moving_family, mu: 0.5, forcing: {family: harmonic, amplitude: 8.0, omega: 3.0}, slope: 1.0, offsets: [-0.6, -0.3, 0.0, 0.3, 0.6]}
    - {name: held_family, mu: 0.5, forcing: {family: harmonic, amplitude: 2.0, omega: 3.0}, slope: 1.0, offsets: [-0.2, -0.1, 0.0, 0.1, 0.2]}
# <<< wazewski

# >>> sweeps (workflow/schemas/sweeps.schema.yaml)
# Ważewski shooting over (mu, A/g): one table per grid (results/sweeps/<name>.csv), one job per mu row.
# A is the bound of sup|a(t)| (harmonic: the amplitude; others: sum of |A_k|).
sweeps:
  seed: 20240607
  t0: 0.0
  horizon: 20.0     # [s]: 3 periods at omega = 1, 25 at omega = 8
  tol: 1.0e-12      # bracket width on the curve [rad]
  slope: 1.0        # curve p = slope (q - pi/2) [1/s]
  n_grid: 65        # starts of the exit map per point
  rtol: 1.0e-10
  atol: 1.0e-12
  confirm: true     # reference solver re-runs the bracket ends (or the survivor)
  grids:
    - {name: harmonic_w1, forcing: {family: harmonic, omega: 1.0},
       mu: {min: 0.0, max: 2.0, n: 11}, amp_over_g: {min: 0.0, max: 3.0, n: 16}}
    - {name: harmonic_w3, forcing: {family: harmonic, omega: 3.0},
       mu: {min: 0.0, max: 2.0, n: 11}, amp_over_g: {min: 0.0, max: 3.0, n: 16}}
    - {name: harmonic_w8, forcing: {family: harmonic, omega: 8.0},
       mu: {min: 0.0, max: 2.0, n: 11}, amp_over_g: {min: 0.0, max: 3.0, n: 16}}
    - {name: multiharmonic, forcing: {family: multiharmonic, weights: [1.0, 0.5, 0.25], omegas: [1.0, 3.0, 7.0]},
       mu: {min: 0.0, max: 2.0, n: 11}, amp_over_g: {min: 0.0, max: 3.0, n: 16}}
    - {name: random_smooth, forcing: {family: random_smooth, max_omega: 10.0, n_modes: 8, seed: 1},
       mu: {min: 0.0, max: 2.0, n: 11}, amp_over_g: {min: 0.0, max: 3.0, n: 16}}
    # Proposition 1's boundary case: lying flat is held for all time where mu |a| >= g (constant a) and
    # mu (|a0| - A) >= g (biased); the survivor of a held interval is the end that comes to rest flat.
    # A flat survivor rests ~1e-13 rad off the horizontal: the reference solver confirms it at 1e-12.
    - {name: flat_constant, forcing: {family: constant}, prefer: boundary, rtol: 1.0e-12, atol: 1.0e-14,
       mu: {min: 0.0, max: 2.0, n: 11}, amp_over_g: {min: 0.0, max: 3.0, n: 16}}
    - {name: flat_biased, forcing: {family: biased_harmonic, omega: 3.0, offset_over_g: 3.0}, prefer: boundary,
       rtol: 1.0e-12, atol: 1.0e-14, mu: {min: 0.0, max: 2.0, n: 11}, amp_over_g: {min: 0.0, max: 2.0, n: 11}}
  scaling:
    grid: harmonic_w3
    tol_points: 8     # points of the tol series (seeded random sample of the grid)
    tols: [1.0e-3, 1.0e-5, 1.0e-7, 1.0e-9, 1.0e-11, 1.0e-13]
    n_points: [2, 4, 8, 16, 32]
    repeats: 2
# <<< sweeps

# >>> equilibria (workflow/schemas/equilibria.schema.yaml)
equilibria:
  seed: 20240611
  rtol: 1.0e-10
  atol: 1.0e-12
  # paper-style case: mu = 0.5, a(t) = 3 sin(4 t) m/s^2, so |a| <= 3 < mu g = 4.905: a band of equilibria
  default:
    mu: 0.5
    forcing: {family: harmonic, amplitude: 3.0, omega: 4.0}
    t0: 0.0
    t1: 10.0
    n_grid: 2001        # odd: pi/2 is a grid point; spacing pi/2000 = 1.6e-3 rad
  stick_sets:
    mus: [0.2, 0.5, 1.0, 2.0]
    a_max: 30.0         # a in [-30, 30] m/s^2: the flat branches appear at |a| >= g/mu
    n_a: 601
  # a(t) = A sin(omega t), A = (A/g) g; 41 x 61 points, each one simulate_batch over 2001 starts
  sweep:
    mu: {min: 0.0, max: 2.0, n: 41}
    amplitude_over_g: {min: 0.0, max: 3.0, n: 61}
    omega: 4.0
    phase: 0.0
    t0: 0.0
    t1: 10.0
    n_grid: 2001
  fan:
    dq: 0.01
    n_q: 40
    p0s: [-1.0, -0.3, 0.0, 0.3, 1.0]
  trajectories:
    inside: [0.1, 0.5, 0.9]
    outside: [-0.4, -0.05, 0.1]
    survivors: 4
# <<< equilibria

# >>> certificates (workflow/schemas/certificates.schema.yaml)
certificates:
  precision_bits: 128
  radius: 1.0e-9        # J = [q* - radius, q* + radius] around the float fixed point of the return map
  cases:
    # the stick-slip orbit of period 2 pi/3 (sticks near q = 1.4435 and q = 1.6981 each period)
    - {name: stick_slip, kind: periodic, mu: 0.5, forcing: {family: harmonic, amplitude: 8.0, omega: 3.0}, q0: 1.4435, p0: 0.0, t0: 0.1875, period: 1}
    # the frictionless slip orbit through q = pi/2 at t = 0, proved by time-reversal symmetry (no 2-D Krawczyk needed)
    - {name: slip_frictionless, kind: symmetric, mu: 0.0, forcing: {family: harmonic, amplitude: 3.0, omega: 3.0}, p0: -0.4755}
    # the friction family's moving case under its Stribeck law: the seed's "falling-free motion, however possibly unstable"
    - {name: stribeck_moving, kind: periodic, mu: 0.5, law: {mu_s: 0.5, mu_d: 0.3, v_s: 0.1, delta: 2.0}, forcing: {family: harmonic, amplitude: 8.0, omega: 3.0}, q0: 1.3849104899098086, p0: 0.0, t0: 0.29, period: 1}
    # a start away from any stick-slip orbit: the attempt must fail, with the reason recorded
    - {name: away_from_orbit, kind: periodic, mu: 0.5, forcing: {family: harmonic, amplitude: 8.0, omega: 3.0}, q0: 1.30, p0: 0.0, t0: 0.1875, period: 1, negative_control: true}
    # negative controls that pass the float pre-step and are refused by the arb proof:
    # J three radii beside the float fixed point of stick_slip (R - q has no sign change on it)
    - {name: shifted_interval, kind: periodic, mu: 0.5, forcing: {family: harmonic, amplitude: 8.0, omega: 3.0}, q0: 1.4435, p0: 0.0, t0: 0.1875, period: 1, shift: 3.0, negative_control: true}
    # a = 0: the start stops on the edge pi/2 - atan(mu) of the stick set to within the enclosure's width
    - {name: grazing_stop, kind: enclosure, mu: 0.5, forcing: {family: constant, a: 0.0}, q0: 0.8, p0: 2.26272781190072, t0: 0.0, t1: 1.0, negative_control: true}
    # a = 8 sin 3t: p touches 0 tangentially near t = 0.437 to within the enclosure's width (the float run sees no stop)
    - {name: tangent_stop, kind: enclosure, mu: 0.5, forcing: {family: harmonic, amplitude: 8.0, omega: 3.0}, q0: 1.2, p0: 1.32043075, t0: 0.0, t1: 0.6, negative_control: true}
    # |a| <= 3 < mu g: a band of permanent equilibria (the equilibria family's default case)
    - {name: equilibria, kind: equilibria, mu: 0.5, forcing: {family: harmonic, amplitude: 3.0, omega: 4.0}}
    # the stick_slip orbit for every mu in [0.499, 0.501]: boxes of width 1e-4, each a certificate (about 3 s of CPU a box)
    - {name: mu_branch, kind: branch, mu: 0.5, forcing: {family: harmonic, amplitude: 8.0, omega: 3.0}, q0: 1.4435, t0: 0.1875, period: 1, param: mu, lo: "0.499", hi: "0.501"}
  # the proved atlas: a certificate attempt at every sweep point of class periodic, one job per sweep chunk
  atlas:
    radii: [1.0e-9, 1.0e-7, 1.0e-5]  # J radii of a stick-slip orbit, tried in turn [rad]
    slip_radii: [1.0e-10, 1.0e-8] # box radii of a slip-only orbit [rad]
    fine_radii: [1.0e-11]         # J radii of a stick-slip orbit tried after radii fail (near-tangent events) [rad]
    budget: 10.0                  # CPU seconds per point
    figure_sweep: harmonic_w3
# <<< certificates

# >>> periodic (workflow/schemas/periodic.schema.yaml)
periodic:
  seed: 20240615
  horizon: 20.0               # [s] shooting horizon of the cases
  departure_threshold: 1.0e-6 # [rad] |q - q_orbit| beyond which a survivor has left its orbit
  cases:
    # the Wazewski family's strong-forcing case: an unstable stick-slip orbit
    - {name: moving, label: "$\\mu=0.5$, $a=8\\sin 3t$", mu: 0.5, forcing: {family: harmonic, amplitude: 8.0, omega: 3.0}}
    # no friction: an unstable slip-only orbit
    - {name: frictionless, label: "$\\mu=0$, $a=3\\sin 3t$", mu: 0.0, forcing: {family: harmonic, amplitude: 3.0, omega: 3.0}}
    # no friction, constant a: the saddle q* = atan2(g, a) (any period; 1 s)
    - {name: saddle, label: "$\\mu=0$, $a=3$", mu: 0.0, forcing: {family: constant, a: 3.0}}
  # -> results/sweeps/horizon.csv: up to 3 points per sweep whose class at the sweep's T = 20 s is
  # finite_horizon, re-shot to 20, 40 and 80 s
  horizon_study:
    sweeps: [harmonic_w1, harmonic_w3, harmonic_w8, multiharmonic, random_smooth, flat_constant, flat_biased]
    horizons: [20.0, 40.0, 80.0]
    per_sweep: 3
# <<< periodic

# >>> animations (workflow/schemas/animations.schema.yaml)
# the rod on its moving pivot beside the phase-strip trace, for a periodic orbit of section periodic
animations:
  cases: [moving]      # names of periodic cases (each must have found an orbit)
  formats: [gif, mp4]  # gif: Pillow; mp4: ffmpeg (Debian)
  n_periods: 3         # periods of the orbit shown
  fps: 15              # frames per second of animation
  speed: 1.0           # seconds of motion per second of animation
  dpi: 80              # 6.4 x 3.2 inch frame: 512 x 256 pixels
  # a Ważewski survivor beside the start s + delta on its line, which falls (one pivot, two rods)
  survivor_pair: {case: moving, delta: 1.0e-3, fps: 15, speed: 1.0, dpi: 80}
  # the exit maps filling in: frame k at horizon T_k = horizon (k+1)/n_frames, from exit_maps.csv
  exit_map: {cases: [held, moving, frictionless], n_frames: 40, fps: 8, dpi: 80}
  # the rod on its moving pivot in 3-D (4.8 x 4.0 inch frame): the cone of sphere.cones, and the located
  # start of a sphere.wazewski case run again to its horizon; trail: seconds of the bob's path shown
  sphere_cone: {fps: 15, speed: 1.0, trail: 1.0, dpi: 80}
  sphere_survivor: {case: linear, fps: 15, speed: 1.0, trail: 1.0, dpi: 80}
# <<< animations

# >>> paper (workflow/schemas/paper.schema.yaml)
paper:
  repository_url: https://github.com/nofall-project/nofall   # \figsource links: <url>/blob/<commit>/<script>
  kernel: nofall          # Jupyter kernel spec of the notebooks (installed into the venv by `make`)
  notebook_timeout: 600   # longest notebook cell [s]
# <<< paper

# >>> friction (workflow/schemas/friction.schema.yaml)
# Friction laws beyond Coulomb: the Coulomb limit on the validation arcs, the four solvers on a Stribeck
# case, inequality (4) per law, Ważewski shooting under Stribeck and its sweep over (mu_s/mu_d, v_s, A/g).
friction:
  seed: 20241217
  n_grid: 257
  coulomb_limit:
    v_s: 0.1
    arcs:   # the validation arcs (validation.orbit.cases) and forced cases with sticks and releases
      - {mu: 0.5, forcing: {family: constant, a: 0.0}, q0: 1.2, p0: 1.0, t1: 2.0}
      - {mu: 0.2, forcing: {family: constant, a: 0.0}, q0: 1.0, p0: 1.5, t1: 1.5}
      - {mu: 0.3, forcing: {family: constant, a: 1.0}, q0: 0.4, p0: 4.0, t1: 1.5}
      - {mu: 0.6, forcing: {family: constant, a: -20.0}, q0: 0.0, p0: 0.0, t1: 1.0}
      - {mu: 0.6, forcing: {family: constant, a: -20.0}, q0: 0.05, p0: -0.3, t1: 1.0}
      - {mu: 0.5, forcing: {family: harmonic, amplitude: 3.0, omega: 2.0}, q0: 1.0, p0: 2.0, t1: 1.5}
      - {mu: 0.3, forcing: {family: harmonic, amplitude: 6.0, omega: 2.0}, q0: 1.6, p0: -1.0, t1: 2.0}
      - {mu: 1.0, forcing: {family: harmonic, amplitude: 9.0, omega: 8.0}, q0: 1.686, p0: 0.0, t1: 3.0}
  agreement:
    law: {mu_s: 0.6, mu_d: 0.35, v_s: 0.3, delta: 2.0, viscous: 0.2}
    forcing: {family: harmonic, amplitude: 6.0, omega: 3.0}
    q0: 1.0
    p0: 1.0
    t1: 2.0
    event: [1.0e-6, 1.0e-8, 1.0e-10, 1.0e-12]
    timestep: [8.0e-4, 4.0e-4, 2.0e-4, 1.0e-4]
    regularized: [1.0e-3, 4.0e-4, 1.0e-4]
  uniqueness:
    laws:
      - {name: coulomb, mu_s: 0.5, mu_d: 0.5, v_s: 0.1}
      - {name: gauss, mu_s: 0.5, mu_d: 0.3, v_s: 0.1, delta: 2.0, viscous: 0.3}
      - {name: exponential, mu_s: 0.5, mu_d: 0.3, v_s: 0.1, delta: 1.0}
      - {name: cusp, mu_s: 0.5, mu_d: 0.3, v_s: 0.1, delta: 0.5}
    forcing: {family: harmonic, amplitude: 5.0, omega: 3.0}
    r_min: 1.0e-8
    r_max: 1.0e-1
    n_bins: 14
    n_pairs: 5000
  shooting:
    horizon: 20.0
    cases:
      # A = 8 > mu_s g: no permanent equilibrium; the seed's moving case under a Stribeck curve
      - {name: moving, law: {mu_s: 0.5, mu_d: 0.3, v_s: 0.1, delta: 2.0}, forcing: {family: harmonic, amplitude: 8.0, omega: 3.0}}
      # viscous friction only (no dry friction): the seed's other closing remark
      - {name: viscous, law: {mu_s: 0.0, mu_d: 0.0, v_s: 1.0, viscous: 0.5}, forcing: {family: harmonic, amplitude: 3.0, omega: 3.0}}
  sweep:
    mu_d: 0.3
    ratios: [1.0, 1.5, 2.0, 3.0]
    v_s: [0.05, 0.5]
    amp_over_g: [0.25, 0.5, 0.75, 1.0, 1.25]   # none equal to mu_s = ratio mu_d (the tangency A = mu_s g)
    omega: 3.0
    horizon: 20.0
# <<< friction

# >>> sphere (workflow/schemas/sphere.schema.yaml)
# The spherical pendulum (docs/sphere.md): one validation table per item under results/sphere/validation/.
sphere:
  seed: 20261222
  figure_t1: 5.0
  planar_limit:
    t1: 20.0
    rtol: 1.0e-12
    atol: 1.0e-15
    cases:   # the planar validation cases: stick and release, release and exit, the upright, a cross
      - {name: stick_release, q0: 1.2, p0: 0.5, amplitude: 5.0, omega: 3.0, mu: 0.3}
      - {name: release_exit, q0: 1.4, p0: 0.0, amplitude: 3.0, omega: 3.0, mu: 0.35}
      - {name: upright, q0: 1.5707963267948966, p0: 0.0, amplitude: 14.0, omega: 7.0, mu: 0.1}
      - {name: cross, q0: 1.9, p0: -1.0, amplitude: 9.0, omega: 5.0, mu: 0.2}
  conservation: {theta: 0.4, phi: 0.3, swirl: 1.5, tilt: 0.3, t1: 20.0}
  stick_caps: {mu: 0.4, a: [1.5, -2.0], n_starts: 400, theta_max: 0.9, rim_skip: 0.02, t1: 0.05}
  cones: {mu: 0.3, amplitude: 8.0, omega: 3.0, periods: 3}
  symmetry: {mu: 0.5, amplitude: 8.0, omega: 3.0, theta: 0.3, phi: 0.2, alphas: [0.7, 1.5, 2.5, -2.0], t1: 5.0}
  regularized: {mu: 0.5, amplitude: 8.0, omega: 3.0, theta: 0.3, phi: 0.2, eps: [1.0e-2, 1.0e-3, 1.0e-4], t1: 0.8}
  work_precision:
    {mu: 0.5, amplitude: 8.0, omega: 3.0, theta: 0.3, phi: 0.2, t1: 0.8, eps: 1.0e-3,
     event_rtols: [1.0e-5, 1.0e-6, 1.0e-7, 1.0e-8, 1.0e-9, 1.0e-10, 1.0e-11], regularized_rtols: [1.0e-4, 1.0e-5, 1.0e-6, 1.0e-7]}
  lipschitz: {mu: 0.5, amplitude: 8.0, omega: 3.0, v_max: 3.0, n_pairs: 20000, regions: {near_rest: [1.0e-9, 1.0e-3], moving: [0.1, 3.0]}}
  eps_delta: {mu: 0.5, theta: 0.3, phi: 0.0, speed: 0.5, t1: 2.0, deltas: [1.0e-2, 1.0e-3, 1.0e-4, 1.0e-5, 1.0e-6, 1.0e-7, 1.0e-8]}
  wazewski:
    t1: 8.0
    t1_max: 16.0   # the horizon rises, a period at a time, while every split meets a survivor
    tol: 1.0e-10
    rtol: 1.0e-12
    n_edge: 4
    map_n: 121
    map_rtol: 1.0e-10
    cases:
      - {name: linear, forcing: linear, mu: 0.5, amplitude: 8.0, omega: 3.0}
      - {name: circular, forcing: circular, mu: 0.3, amplitude: 8.0, omega: 3.0}
  never_fall: {mu: 0.3, omega: 3.0, ratios: [0.5, 0.9, 0.99, 1.01, 1.1, 1.5, 2.0, 2.72], n_phi: 73, rtol: 1.0e-12}
  sweeps:   # the winding subdivision over (mu, A/g), one chunk per (forcing, mu); check runs to each horizon
    omega: 3.0
    forcings: [linear, circular]
    mus: [0.1, 0.3, 0.5, 0.8]
    ratios: [0.2, 0.6, 1.0, 1.4]
    t1: 8.0
    t1_max: 16.0
    tol: 1.0e-10
    rtol: 1.0e-12
    n_edge: 4
    horizons: [20.0, 40.0, 80.0]
# <<< sphere
