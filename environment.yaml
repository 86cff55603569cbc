# Conda/mamba equivalent of `make run`'s .venv: `mamba env create -f environment.yaml`,
# then `conda activate armvae && snakemake --cores 2`.
# Versions are those pinned in pyproject.toml (tests/test_environment.py keeps the two in step).
name: armvae
channels:
  - conda-forge
dependencies:
  - python=3.11
  - pip
  - pip:
      - torch==2.13.0
      - numpy==2.4.6
      - scipy==1.17.1
      - scikit-learn==1.9.1
      - pandas==3.1.2
      - matplotlib==3.11.2
      - seaborn==0.13.2
      - tqdm==4.70.1
      - pyyaml==6.0.4
      - snakemake==9.27.1
      - papermill==2.7.0
      - ipykernel==7.4.0
      - jupyterlab==4.6.7
      - pytest==9.2.0
      - -e .
