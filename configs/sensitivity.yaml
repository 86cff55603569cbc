# The sensitivity study (docs/method.md §9, docs/workflow.md): the paper's anchor
# configurations on 2d, trained long enough for their numbers to settle (the metric curves show it),
# once per alternative of each choice the paper leaves open, one choice varied at a time.
#   snakemake --cores 2 --configfile configs/sensitivity.yaml
# Keys not named here keep their values from config.yaml; `families` replaces the whole grid.
name: sensitivity
results: results/sensitivity
variants: [2d]
dataset:
  n_trajectories: 50000
training:
  epochs: 20
  extra_seeds: {seeds: [], models: []}
  snapshots: {epochs: [2, 5, 10], models: selected}
# the paper's anchors: the AE (always), VAE (1, 0), beta-VAE (5, 0) and (100, 0), Decorr VAE (1, 5),
# beta-Decorr VAE (5, 5) and (100, 10); a family is a product, so (5, 10) and (100, 5) come along
families:
  VAE:             {beta: [1], gamma: [0]}
  beta-VAE:        {beta: [5, 100], gamma: [0]}
  Decorr VAE:      {beta: [1], gamma: [5]}
  beta-Decorr VAE: {beta: [5, 100], gamma: [5, 10]}
references:
  encoders: []
figures:
  selected: [[1, 0], [5, 0], [100, 0], [1, 5], [5, 5], [100, 10]]
# every alternative of every choice, against config.yaml's own values (the baseline)
sensitivity:
  normalisation: [minmax, none]
  reconstruction: [mean]
  decov_on: [mu]
  reconstruction_weight: [2]  # the paper's KL sits at about half this project's beta (kl_matched)
  code: [z]
  reconstruct_from: [z]
  correlation: [spearman]
  matching: [best, probe]
