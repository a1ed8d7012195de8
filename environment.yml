# Conda users: `conda env create -f environment.yml`. The pins live in requirements.txt only,
# so this environment and the .venv that `make` builds cannot drift apart.
name: abrasion-replication
channels:
  - conda-forge
dependencies:
  - python=3.11
  - pip
  - pip:
      - -r requirements.txt
      - -e .
