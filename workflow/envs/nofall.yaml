# Software of every rule: Python 3.11 and the nofall package with its pinned dependencies
# (pyproject.toml). Used with `snakemake --sdm conda`; the default local run uses the project venv.
channels:
  - conda-forge
  - nodefaults
dependencies:
  - python=3.11
  - pip
  - pip:
      - -e ../..
