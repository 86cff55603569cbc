# The smoke study cut down for `make test-slurm` (--configfile configs/smoke.yaml
# tests/slurm/smoke_3d.yaml): the 3d variant, where the planted failure is, one reference encoder
# and three runs: the AE and the models of figures.selected, one seed each. Every rule of the
# smoke study still runs as a SLURM job, in 20 jobs instead of the smoke study's 61 (the local
# `all` aside).
variants: [3d]
references: {encoders: [pca]}
training: {extra_seeds: {seeds: [], models: []}}
families:
  VAE:             {beta: [1], gamma: [0]}
  beta-Decorr VAE: {beta: [5], gamma: [1]}
