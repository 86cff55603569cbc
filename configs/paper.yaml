# Reference scale of the published study (docs/method.md §8): N = 1,000,000 per variant, 100 epochs.
# GPU or cluster work: about 40 minutes of a CPU core per training run in compiled bf16 (AMX),
# an estimated 2 to 4.5 times that in fp32 on a CPU without fast bf16 (README, Scales).
#   snakemake --cores 2 --configfile configs/paper.yaml
# Keys not named here keep their values from config.yaml (Snakemake merges the two); naming
# `families` here would replace the whole grid (README, Scales).
name: paper
results: results/paper
dataset:
  n_trajectories: 1000000
training:
  epochs: 100
  compile: true              # ~30 s of compiling per job, then steps ~7 % (fp32) to ~25 % (bf16) faster
  snapshots: {epochs: [1, 3, 10, 30], models: selected}
evaluation:
  metric_samples: 10000
  dci_trees: 50
