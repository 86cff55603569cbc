# Default scale: the full grid on both variants, sized for `snakemake --cores 2` on a 2-core
# machine (what it takes on the machines measured so far: docs/benchmarks.md). The other scales
# (configs/paper.yaml, configs/smoke.yaml) override only what differs: `snakemake --cores 2 --configfile configs/paper.yaml`.
# Every key is documented in workflow/schemas/config.schema.yaml, which the Snakefile validates.
name: default
results: results
archives: docs/results       # finished studies kept in the repository: `snakemake ... archive`
variants: [2d, 3d]

dataset:
  n_trajectories: 20000      # per variant; split 70/30 into train and test
  train_fraction: 0.7
  timesteps: 100             # T
  link_lengths: [0.5, 0.5]   # l1, l2 in metres
  seed: 0                    # the same seed gives 2d and 3d the same motions

model:                       # docs/method.md §4; the decoder mirrors the encoder
  hidden: [512, 256, 128, 128] # encoder FC sizes (Linear, BatchNorm1d, ReLU each)
  latent_dim: 15

training:
  epochs: 8
  batch_size: 256
  learning_rate: 1.0e-3      # Adam
  seeds: [0]                 # several seeds per configuration: [0, 1, 2]
  extra_seeds:               # more seeds where the findings rest on them: a spread in Table 1
    seeds: [1, 2]            # and a yardstick for the claims (armvae.paper)
    models: [ae, [1, 0]]     # the AE and [beta, gamma] pairs of the grid
  snapshots:                 # metrics along training: the weights at these epochs are kept and
    epochs: [1, 2, 4]        # scored like the last one (metrics.csv's epoch column); [] for none
    models: selected         # the models of figures.selected | all
  threads: 1                 # per training job: two 1-thread jobs use 2 cores best
  compile: false             # torch.compile: faster steps after a compilation per job (docs/benchmarks.md)
  precision: auto            # bf16 where the CPU (AMX, AVX512-BF16) or GPU computes it fast, else fp32
  # docs/method.md §9: what the paper leaves open in training (changing one re-trains every run
  # it changes: decov_on only those with gamma > 0)
  normalisation: standardise # per channel: standardise (mean 0, sd 1) | minmax (to [0, 1]) | none
  reconstruction: sum        # squared error over a trajectory's T*D values: sum | mean
  decov_on: z                # the code DeCov decorrelates: z (the sample) | mu
  reconstruction_weight: 1   # w in w recon + beta KL + gamma DeCov (the AE's loss is recon alone)

# docs/method.md §5: each family is the product of its hyper-parameters' lists; a configuration
# that several families share is trained once. The AE baseline is always trained besides.
families:
  VAE:             {beta: [1], gamma: [0]}
  beta-VAE:        {beta: [1, 5, 10, 50, 100], gamma: [0]}
  Decorr VAE:      {beta: [1], gamma: [0, 0.01, 0.1, 1, 5, 10, 50, 100]}
  beta-Decorr VAE: {beta: [0.1, 5, 10, 50, 100], gamma: [0.01, 0.1, 1, 5, 10, 50, 100]}
  # the field's answers to the same problem, beside the paper's (armvae.families): beta-TCVAE's
  # beta on the total correlation (beta 1 is the VAE (1, 0), weight for weight: not trained
  # twice); DIP-VAE's lambda_d = lambda_d_factor * lambda_od, 10 for I and 1 for II as Kumar et
  # al. chose
  beta-TCVAE:      {beta: [5, 10]}
  DIP-VAE-I:       {lambda_od: [1, 10], lambda_d_factor: [10]}
  DIP-VAE-II:      {lambda_od: [1, 10], lambda_d_factor: [1]}

evaluation:                  # docs/method.md §6, on each variant's test split
  seed: 0                    # subsamples, prior draws
  metric_samples: 3000       # subsample for MIG and DCI, whose cost grows faster than linearly
  mig_bins: 20               # histogram bins per factor and latent for MIG
  active_threshold: 0.01     # a latent is active where Var_x(mu) exceeds this (active_units)
  # docs/method.md §9: what the paper leaves open in its metrics (changing one re-trains nothing)
  code: mu                   # the code the metrics read: mu | z (a sample of the posterior)
  reconstruct_from: mu       # what the MAE decodes: mu | z
  correlation: pearson       # |r| of factors and latents: pearson | spearman (ranks)
  matching: assignment       # mean_corr: assignment (one latent per factor) | best (per factor) | probe (linear regression)
  dci_trees: 10              # extra-trees regressor per factor for DCI
  prior_samples: 1000        # z ~ N(0, I) decodings for the kinematic error of the prior
  traversal_values: 10       # latent traversals (figure 5): values in [-range, range]
  traversal_range: 3.0

# The sensitivity study (configs/sensitivity.yaml): alternative values of the choices above, one
# varied at a time against this config's own; none here
sensitivity: {}

# docs/method.md §6: reference encoders scored with exactly the same metrics, each its own job:
# PCA and FastICA (scikit-learn) of every channel or of the joint angles, random codes
references:
  encoders: [pca, pca_joints, ica, ica_joints, random]
  fit_samples: 20000         # training trajectories each is fitted on (a seeded subsample)

figures:
  width: page      # figures 1, 2, 3, 5 at a paper's page (7 in) | column (3.5 in); docs/workflow.md
  seed: 0          # picks the trajectories drawn in figure 1
  examples: 10     # trajectories per split in figure 1
  # [beta, gamma] of the models drawn in figure 5 and the training curves (docs/workflow.md): VAE;
  # beta-VAE beta 5, 100; Decorr VAE gamma 0.1, 5, 100; beta-Decorr VAE (5, 5), (100, 10), (0.1, 5)
  selected: [[1, 0], [5, 0], [100, 0], [1, 0.1], [1, 5], [1, 100], [5, 5], [100, 10], [0.1, 5]]
