# Tiny scale for the tests: a handful of configurations, tiny N, two epochs.
#   snakemake --cores 2 --configfile configs/smoke.yaml
name: smoke
results: results/smoke
archives: none       # joins no archived study: the tests' smoke studies stand alone
dataset:
  n_trajectories: 400
training:
  epochs: 2
  batch_size: 64
  extra_seeds: {seeds: [1], models: [ae]}   # one more AE seed: the seed spread path, cheaply
  snapshots: {epochs: [1], models: selected} # metrics along training, one epoch before the last
families:
  VAE:             {beta: [1], gamma: [0]}
  beta-VAE:        {beta: [1, 5], gamma: [0]}
  Decorr VAE:      {beta: [1], gamma: [0, 1]}
  beta-Decorr VAE: {beta: [5], gamma: [1]}
  beta-TCVAE:      {beta: [1, 5]}
  DIP-VAE-II:      {lambda_od: [1], lambda_d_factor: [1]}
references:
  encoders: [pca, ica_joints]  # a linear and a non-Gaussian one of the five: fewer jobs
evaluation:
  metric_samples: 100
  dci_trees: 5
  prior_samples: 50
figures:
  examples: 3
  selected: [[1, 0], [5, 1]]
