# CI-sized run: the same cases as config/config.yaml with short ladders, one timing repeat and fewer
# samples (the whole validation family in well under a minute on 2 cores). Merged over config.yaml:
#   snakemake -j2 --configfile config/quick.yaml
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
