# Seed 2 of the weighted budget study (docs/method.md §8): the same runs at training seed 2 (the
# data stay seed 0's), so that the budget-scale tables and claims get a seed spread. One seed is
# about one sitting of a 2-core machine; its archive, docs/results/budget-weighted-seed2, is
# joined with the other seeds' by armvae.report (a study's seeds are its archives that differ
# only in training.seeds). An overlay of the weighted budget study, named after it:
#   snakemake --cores 2 --configfile configs/budget.yaml configs/budget-weighted.yaml \
#     configs/budget-weighted-seed2.yaml
name: budget-weighted-seed2
results: results/budget-weighted-seed2
training:
  seeds: [2]
