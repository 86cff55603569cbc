# Reference scale of the published study (docs/method.md §8): N = 1,000,000 per variant, 100 epochs.
# GPU or cluster work: about an hour of a CPU core per training run.
#   snakemake --cores 2 --configfile configs/paper.yaml
# Keys not named here keep their values from config.yaml (Snakemake merges the two); naming
# `families` here would replace the whole grid (README, Scales).
name: paper
results: results/paper
dataset:
  n_trajectories: 1000000
training:
  epochs: 100
  compile: true              # ~30 s per job buys back ~7 % of an hour and a half
  snapshots: {epochs: [1, 3, 10, 30], models: selected}
evaluation:
  metric_samples: 10000
  dci_trees: 50
