# The budget study (docs/method.md §9): the paper's seven anchor configurations on 2d at the paper's
# data size, N = 1,000,000 (700,000 training trajectories), for as many epochs as the study's time
# budget allows on a 2-core machine without fast bf16 (docs/method.md §8), to see which of Table 1's
# gaps close with the budget.
#   snakemake --cores 2 --configfile configs/budget.yaml
# Keys not named here keep their values from config.yaml; `families` replaces the whole grid.
name: budget
results: results/budget
variants: [2d]
dataset:
  n_trajectories: 1000000
training:
  epochs: 10
  extra_seeds: {seeds: [], models: []}
  snapshots: {epochs: [1, 2, 3, 5, 7], models: all}   # geometric epochs: the budget curves
# the paper's anchors: the AE (always), VAE (1, 0), beta-VAE (5, 0) and (100, 0), Decorr VAE (1, 5),
# beta-Decorr VAE (5, 5) and (100, 10); a family is a product, so (100, 10) is a family of its own
# here (the sensitivity study trains (5, 10) and (100, 5) besides)
families:
  VAE:             {beta: [1], gamma: [0]}
  beta-VAE:        {beta: [5, 100], gamma: [0]}
  Decorr VAE:      {beta: [1], gamma: [5]}
  beta-Decorr VAE: {beta: [5], gamma: [5]}
  beta-Decorr VAE (beta 100): {beta: [100], gamma: [10]}
evaluation:                  # the paper scale's metric sample sizes (configs/paper.yaml)
  metric_samples: 10000
  dci_trees: 50
references:
  encoders: []
figures:
  selected: [[1, 0], [5, 0], [100, 0], [1, 5], [5, 5], [100, 10]]
