# The study's software environment for conda/mamba users, the same packages and versions as
# pyproject.toml (tests/test_environment.py keeps the two in step), and the environment of every
# rule (`conda:`), so that `snakemake --software-deployment-method conda` builds it by itself.
# By hand: `mamba env create -f environment.yaml && conda activate armvae && pip install -e .`
# (the last step for the notebooks in JupyterLab; the workflow finds src/armvae by itself).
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
      - pillow==13.0.0
      - tqdm==4.70.1
      - pyyaml==6.0.4
      - snakemake==9.27.1
      - papermill==2.7.0
      - ipykernel==7.4.0
      - jupyterlab==4.6.7
      - ipywidgets==8.1.9
      - itables==2.9.1
      - jsonschema==4.23.0   # pyproject.toml says why
