# CI-sized run: the same cases as config/config.yaml with short ladders, one timing repeat and fewer
# samples (the whole validation family in well under a minute on 2 cores). Merged over config.yaml:
#   snakemake -j2 --configfile config/quick.yaml
# Written under results-quick/ (never into the full run's results/), archive
# results-quick/archive/nofall-results-quick-<version>.tar.gz.
results_dir: results-quick
name: quick
validation:
  orbit:
    settings: {event: 1.0e-12, reference: 1.0e-12, timestep: 1.0e-3, regularized: 1.0e-4}
  work_precision:
    ladders:
      event: [1.0e-4, 1.0e-6, 1.0e-8, 1.0e-10, 1.0e-12]
      reference: [1.0e-4, 1.0e-6, 1.0e-8, 1.0e-10]
      timestep: [1.0e-2, 1.0e-3, 1.0e-4]
      regularized: [1.0e-2, 1.0e-3]
    timing_repeats: 1
    forced:
      mu: 1.0
      forcing: {family: harmonic, amplitude: 9.0, omega: 8.0}
      q0: 1.686
      p0: 0.0
      t1: 2.0
  energy:
    conservative: {a: 1.0, q0: 1.0, p0: 0.0, t1: 4.0}
    dissipative: {mu: 0.2, a: 1.0, q0: 1.0, p0: 3.0, t1: 4.0}
    ladders:
      event: [1.0e-6, 1.0e-12]
      reference: [1.0e-6, 1.0e-12]
      timestep: [1.0e-3, 1.0e-4]
      regularized: [1.0e-3, 1.0e-4]
  apriori:
    n_samples: 20000
    n_plot: 500
  # Siconos: two steps, two arcs and two forced cases (the full ladder's 1e-5 takes minutes)
  siconos:
    h: [1.0e-3, 1.0e-4]
    # the nonlinear form where N changes sign (as in config.yaml), here the one such case
    nonlinear_cases: [stick_release_exit]
    orbit_cases: [stop_and_stick, near_flat_stick]
    cases:
      - {name: stick_release_exit, mu: 0.3, forcing: {family: harmonic, amplitude: 6.0, omega: 2.0}, q0: 1.6, p0: -1.0, t1: 2.0}
      - {name: four_stick_chain, mu: 1.0, forcing: {family: harmonic, amplitude: 9.0, omega: 8.0}, q0: 1.686, p0: 0.0, t1: 3.0}

# >>> uniqueness (workflow/schemas/uniqueness.schema.yaml)
uniqueness:
  rho:
    n_bins: 9
    n_pairs: 2000
  transversality: {n_q: 100, n_t: 100}
  solvers:
    ladders:
      event: [1.0e-4, 1.0e-8, 1.0e-12]
      timestep: [1.0e-3, 1.0e-4]
      regularized: [1.0e-3, 1.0e-4]
# <<< uniqueness

# >>> continuity (workflow/schemas/continuity.schema.yaml)
continuity:
  eps_delta:
    deltas: [1.0e-1, 1.0e-3, 1.0e-5, 1.0e-7, 1.0e-9]
  exit_map:
    n_grid: 201
    refine_steps: 20
# <<< continuity

# >>> wazewski (workflow/schemas/wazewski.schema.yaml)
# CI size: 10 s horizon, coarser scans, three-curve families (lists replace config.yaml's lists).
wazewski:
  horizon: 10.0
  n_grid: 129
  map_points: 201
  families:
    - {name: moving_family, mu: 0.5, forcing: {family: harmonic, amplitude: 8.0, omega: 3.0}, slope: 1.0, offsets: [-0.3, 0.0, 0.3]}
    - {name: held_family, mu: 0.5, forcing: {family: harmonic, amplitude: 2.0, omega: 3.0}, slope: 1.0, offsets: [-0.1, 0.0, 0.1]}
# <<< wazewski

# >>> sweeps (workflow/schemas/sweeps.schema.yaml)
# CI size: two sweeps of 3 x 4 points and one boundary sweep of 3 x 3 over 10 s (a list replaces config.yaml's list).
sweeps:
  horizon: 10.0
  grids:
    - {name: harmonic_w1, forcing: {family: harmonic, omega: 1.0},
       mu: {min: 0.0, max: 2.0, n: 3}, amp_over_g: {min: 0.0, max: 3.0, n: 4}}
    - {name: random_smooth, forcing: {family: random_smooth, max_omega: 10.0, n_modes: 8, seed: 1},
       mu: {min: 0.0, max: 2.0, n: 3}, amp_over_g: {min: 0.0, max: 3.0, n: 4}}
    - {name: flat_biased, forcing: {family: biased_harmonic, omega: 3.0, offset_over_g: 3.0}, prefer: boundary,
       rtol: 1.0e-12, atol: 1.0e-14, mu: {min: 0.0, max: 1.0, n: 3}, amp_over_g: {min: 0.0, max: 2.0, n: 3}}
  scaling:
    grid: harmonic_w1
    tol_points: 2
    tols: [1.0e-4, 1.0e-12]
    n_points: [1, 2]
    repeats: 1
# <<< sweeps

# >>> equilibria (workflow/schemas/equilibria.schema.yaml)
equilibria:
  default: {n_grid: 401}
  stick_sets: {n_a: 201}
  sweep:
    mu: {min: 0.0, max: 2.0, n: 11}
    amplitude_over_g: {min: 0.0, max: 3.0, n: 13}
    t1: 4.0
    n_grid: 401
  fan: {n_q: 12}
# <<< equilibria

# >>> certificates (workflow/schemas/certificates.schema.yaml)
# (each proof takes seconds: the quick run attempts the same cases, the branch over two boxes instead of twenty;
# the atlas draws its one harmonic sweep)
certificates:
  atlas: {figure_sweep: harmonic_w1}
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
    # the stick_slip orbit for every mu in [0.4999, 0.5001]: the two boxes of width 1e-4 next to mu = 0.5
    - {name: mu_branch, kind: branch, mu: 0.5, forcing: {family: harmonic, amplitude: 8.0, omega: 3.0}, q0: 1.4435, t0: 0.1875, period: 1, param: mu, lo: "0.4999", hi: "0.5001"}
# <<< certificates

# >>> periodic (workflow/schemas/periodic.schema.yaml)
# CI size: 10 s horizon, at most one finite-horizon point of two sweeps at two horizons (the cases are those of config.yaml).
periodic:
  horizon: 10.0
  cases:
    - {name: moving, label: "$\\mu=0.5$, $a=8\\sin 3t$", mu: 0.5, forcing: {family: harmonic, amplitude: 8.0, omega: 3.0}}
    - {name: frictionless, label: "$\\mu=0$, $a=3\\sin 3t$", mu: 0.0, forcing: {family: harmonic, amplitude: 3.0, omega: 3.0}}
    - {name: saddle, label: "$\\mu=0$, $a=3$", mu: 0.0, forcing: {family: constant, a: 3.0}}
  horizon_study:
    sweeps: [harmonic_w1, random_smooth]
    horizons: [10.0, 20.0]
    per_sweep: 1
# <<< periodic

# >>> paper (workflow/schemas/paper.schema.yaml)
# (the paper, notebooks and archive are the same for the quick run: nothing to shrink)
# <<< paper

# >>> friction (workflow/schemas/friction.schema.yaml)
# CI size: two arcs, short ladders, 2 x 3 x 2 sweep points to 10 s on a 65-point first scan.
friction:
  n_grid: 65
  coulomb_limit:
    arcs:
      - {mu: 0.5, forcing: {family: constant, a: 0.0}, q0: 1.2, p0: 1.0, t1: 2.0}
      - {mu: 1.0, forcing: {family: harmonic, amplitude: 9.0, omega: 8.0}, q0: 1.686, p0: 0.0, t1: 3.0}
  agreement:
    event: [1.0e-6, 1.0e-8, 1.0e-10]
    timestep: [4.0e-4, 2.0e-4]
    regularized: [1.0e-3, 4.0e-4]
  uniqueness: {n_bins: 6, n_pairs: 500}
  shooting: {horizon: 10.0}
  sweep:
    ratios: [1.0, 2.0]
    v_s: [0.1]
    amp_over_g: [0.2, 0.5, 1.1]   # 0.5: between mu_d and mu_s = 0.6 at ratio 2
    horizon: 10.0
# <<< friction

# >>> sphere (workflow/schemas/sphere.schema.yaml)
# CI size: two planar cases (a list replaces config.yaml's list), fewer random starts and pairs.
sphere:
  planar_limit:
    cases:
      - {name: stick_release, q0: 1.2, p0: 0.5, amplitude: 5.0, omega: 3.0, mu: 0.3}
      - {name: cross, q0: 1.9, p0: -1.0, amplitude: 9.0, omega: 5.0, mu: 0.2}
  stick_caps: {n_starts: 40}
  symmetry: {alphas: [0.7, 2.5]}
  lipschitz: {n_pairs: 500}
  wazewski: {map_n: 41}
  never_fall: {ratios: [0.5, 0.99, 1.01, 2.72]}
  sweeps: {mus: [0.3, 0.8], ratios: [0.2, 1.0]}
# <<< sphere

# >>> animations (workflow/schemas/animations.schema.yaml)
# CI size: few frames (the frame size and the orbit animation are config.yaml's)
animations:
  survivor_pair: {fps: 6, speed: 2.0, dpi: 80}
  exit_map: {n_frames: 6, fps: 3, dpi: 80}
  sphere_cone: {fps: 6, speed: 2.0}
  sphere_survivor: {fps: 6, speed: 2.0}
# <<< animations
