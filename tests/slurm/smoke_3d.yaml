# The smoke study cut down for `make test-slurm` (--configfile configs/smoke.yaml
# tests/slurm/smoke_3d.yaml): the 3d variant, where the planted failure is, and one reference
# encoder. Every rule of the smoke study still runs as a SLURM job, in 22 jobs instead of 49.
variants: [3d]
references: {encoders: [pca]}
