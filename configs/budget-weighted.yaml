# The budget study with the reconstruction weighted twice (docs/method.md §8): the paper's latent
# KLs are this project's at about half its betas, and `training.reconstruction_weight: 2`
# reproduces them (the sensitivity study, at 35,000 trajectories x 20 epochs). Here that weight at
# the budget study's data size and epochs, read with both mean correlations, to see what of the
# paper's Table 1 comes back with all three at once. An overlay of the budget study, named after
# it on the command line:
#   snakemake --cores 2 --configfile configs/budget.yaml configs/budget-weighted.yaml
# Its budget curves join only the archived studies that trained alike (armvae.report.budget).
name: budget-weighted
results: results/budget-weighted
training:
  reconstruction_weight: 2
