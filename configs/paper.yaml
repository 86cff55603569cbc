# Reference scale of the published study (docs/method.md §8): N = 1,000,000 per variant, 100 epochs.
# GPU or cluster work (docs/cluster.md; what a job costs on a CPU core: docs/benchmarks.md).
#   snakemake --cores 2 --configfile configs/paper.yaml
# Keys not named here keep their values from config.yaml (Snakemake merges the two); naming
# `families` here would replace the whole grid (docs/method.md §8).
name: paper
results: results/paper
dataset:
  n_trajectories: 1000000
training:
  epochs: 100
  compile: true              # a compilation per job, then faster steps (docs/benchmarks.md)
  snapshots: {epochs: [1, 3, 10, 30], models: selected}
evaluation:
  metric_samples: 10000
  dci_trees: 50
