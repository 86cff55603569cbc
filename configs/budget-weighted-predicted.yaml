# The test of a prediction (docs/results.md, "The prediction"): the paper's three Table 1
# configurations that no budget-scale study had trained, at the weighted budget study's scale, to
# compare with what the weight-2 reading predicted for them (docs/predictions/weight-2.csv,
# committed before these runs). An overlay of the weighted budget study, named after it:
#   snakemake --cores 2 --configfile configs/budget.yaml configs/budget-weighted.yaml \
#     configs/budget-weighted-predicted.yaml
name: budget-weighted-predicted
results: results/budget-weighted-predicted
families:
  Decorr VAE:      {beta: [1], gamma: [0.1, 100]}
  beta-Decorr VAE: {beta: [0.1], gamma: [5]}
figures:
  selected: [[1, 0.1], [1, 100], [0.1, 5]]
training:
  # the prediction is at the largest budget only: no snapshots to score, a third less to run
  snapshots: {epochs: [], models: all}
