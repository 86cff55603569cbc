# Seed 1 of the default study: every configuration at training seed 1 (the data stay seed 0's),
# so that every default-scale table (Table 1, the paper side by side, the claims, the families)
# gets a seed spread. Its AE and VAE (1, 0) at seed 1 were already trained there (its
# extra_seeds): this overlay asks for no extra seeds, and the join keeps each run once, checking
# that both archives hold the same numbers for it. Its archive, docs/results/default-seed1, is
# joined with the default study's by seed (armvae.records.archive.join_seeds):
#   snakemake --cores 2 --configfile configs/default-seed1.yaml
name: default-seed1
results: results/default-seed1
training:
  seeds: [1]
  extra_seeds: {seeds: [], models: []}
