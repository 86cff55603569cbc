$schema: "https://json-schema.org/draft/2020-12/schema"
description: >
  The study's configuration (config.yaml, or a scale under configs/ given with --configfile).
  Validated in the Snakefile before any job starts; every key is required and no other is allowed,
  so a typo fails loudly instead of being ignored.
type: object
$defs:
  grid: # one hyper-parameter's values in a family's sweep
    {type: array, minItems: 1, uniqueItems: true, items: {type: number, minimum: 0}}
additionalProperties: false
required: [name, results, archives, variants, dataset, model, training, families, evaluation,
           sensitivity, references, figures]
properties:
  name:
    type: string
    pattern: "^[A-Za-z0-9_.-]+$"
    description: Name of this configuration, recorded in every output it produces.
  results:
    type: string
    minLength: 1
    description: Folder (relative to the working directory) that all outputs go under.
  archives:
    type: string
    minLength: 1
    description: >
      Folder of the studies archived as data (rule archive writes <archives>/<name>/), as found
      from the working directory or else from the checkout; the budget curves join every study
      archived there that trained with the same training choices. A folder missing or unreadable
      is refused before any job; `none` joins none (and cannot be archived into).
  variants:
    type: array
    minItems: 1
    uniqueItems: true
    items: {enum: ["2d", "3d"]}
    description: Which trajectory variants to build and train on.
  dataset:
    type: object
    additionalProperties: false
    required: [n_trajectories, train_fraction, timesteps, link_lengths, seed]
    properties:
      n_trajectories: {type: integer, minimum: 10, description: Trajectories per variant (train + test).}
      train_fraction: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1}
      timesteps: {type: integer, minimum: 2, description: T, samples per trajectory.}
      link_lengths:
        type: array
        items: {type: number, exclusiveMinimum: 0}
        minItems: 2
        maxItems: 2
        description: Link lengths l1, l2 in metres.
      seed: {type: integer, minimum: 0}
  model:
    type: object
    additionalProperties: false
    required: [hidden, latent_dim]
    properties:
      hidden:
        type: array
        minItems: 1
        items: {type: integer, minimum: 1}
        description: Encoder hidden layer sizes; the decoder mirrors them.
      latent_dim:
        type: integer
        minimum: 2
        description: Latents of the code; at least 2, as MIG and SAP compare a factor's two best latents.
  training:
    type: object
    additionalProperties: false
    required: [epochs, batch_size, learning_rate, seeds, extra_seeds, snapshots, threads, compile,
      precision, normalisation, reconstruction, decov_on, reconstruction_weight]
    properties:
      threads: {type: integer, minimum: 1, description: Threads per training job.}
      epochs: {type: integer, minimum: 1}
      batch_size: {type: integer, minimum: 2, description: "At least 2: BatchNorm needs two samples."}
      learning_rate: {type: number, exclusiveMinimum: 0}
      compile:
        type: boolean
        description: >
          Train through torch.compile: faster steps for a compilation per job, so worth it only
          for long runs (configs/paper.yaml; docs/benchmarks.md measures both).
      precision:
        enum: [auto, bf16, fp32]
        description: >
          The precision of the training step's matrix products: bf16 (autocast; master weights,
          the optimizer and the loss terms stay fp32), fp32, or auto: bf16 where the device
          computes it fast (a CPU with AMX or AVX512-BF16, a CUDA device with bf16), fp32
          elsewhere. The precision used is recorded in run.json and model.pt.
      normalisation:
        enum: [standardise, minmax, none]
        description: >
          What the models read, per channel from the training split: standardised (mean 0,
          standard deviation 1), min-max scaled to [0, 1], or metres and radians as they are.
          recon_mae is in these units.
      reconstruction:
        enum: [sum, mean]
        description: >
          The reconstruction term: the squared error summed over a trajectory's T*D values, or
          their mean (which weighs beta's KL and gamma's DeCov T*D times more).
      decov_on:
        enum: [z, mu]
        description: >
          The code whose batch covariance DeCov penalises: the posterior sample z, or its mean mu
          (no sampling noise in the covariance). Runs without DeCov weight (the AE, gamma 0)
          train with z either way.
      reconstruction_weight:
        type: number
        exclusiveMinimum: 0
        description: >
          The reconstruction term's weight w in w recon + beta KL + gamma DeCov: 2 weighs the
          KL and DeCov half as much (the paper's runs reach their KL at about half this
          project's beta, tables/kl_matched). The AE, whose loss is recon alone, keeps 1.
      seeds:
        type: array
        minItems: 1
        uniqueItems: true
        items: {type: integer, minimum: 0}
      extra_seeds:
        type: object
        additionalProperties: false
        required: [seeds, models]
        description: >
          More seeds for some configurations of the grid (those Table 1 and the paper's claims
          rest on), besides training.seeds for all: a spread where it decides.
        properties:
          seeds: {type: array, uniqueItems: true, items: {type: integer, minimum: 0}}
          models:
            type: array
            uniqueItems: true
            items:
              oneOf:
                - const: ae
                - {type: array, minItems: 2, maxItems: 2, items: {type: number, minimum: 0}}
            description: The AE as "ae", a VAE as its [beta, gamma] (a pair of the grid).
      snapshots:
        type: object
        additionalProperties: false
        required: [epochs, models]
        description: >
          Metrics along training: the weights at these epochs are kept in model.pt and scored
          like the final ones (metrics.csv's epoch column, the metric-curves figure).
        properties:
          epochs:
            type: array
            uniqueItems: true
            items: {type: integer, minimum: 1}
            description: Epochs before the last (training.epochs, always scored); [] for none.
          models:
            enum: [selected, all]
            description: The runs that keep them, those of figures.selected or every run.
  families:
    type: object
    minProperties: 1
    description: >
      Model families: a name of the catalogue (armvae.families; tests/test_families.py checks
      these entries against it), or such a name and a label of its own in parentheses
      ("beta-Decorr VAE (beta 100)"), -> a list per hyper-parameter, whose product is the
      family's sweep. The AE baseline is always trained besides.
    additionalProperties: false
    patternProperties:
      '^VAE( \(.+\))?$':
        type: object
        additionalProperties: false
        required: [beta, gamma]
        properties:
          beta: {$ref: "#/$defs/grid"}
          gamma: {$ref: "#/$defs/grid"}
      '^beta-VAE( \(.+\))?$':
        type: object
        additionalProperties: false
        required: [beta, gamma]
        properties:
          beta: {$ref: "#/$defs/grid"}
          gamma: {$ref: "#/$defs/grid"}
      '^Decorr VAE( \(.+\))?$':
        type: object
        additionalProperties: false
        required: [beta, gamma]
        properties:
          beta: {$ref: "#/$defs/grid"}
          gamma: {$ref: "#/$defs/grid"}
      '^beta-Decorr VAE( \(.+\))?$':
        type: object
        additionalProperties: false
        required: [beta, gamma]
        properties:
          beta: {$ref: "#/$defs/grid"}
          gamma: {$ref: "#/$defs/grid"}
      '^beta-TCVAE( \(.+\))?$':
        type: object
        additionalProperties: false
        required: [beta]
        properties:
          beta: {$ref: "#/$defs/grid"}
      '^DIP-VAE-I( \(.+\))?$':
        type: object
        additionalProperties: false
        required: [lambda_od, lambda_d_factor]
        properties:
          lambda_od: {$ref: "#/$defs/grid"}
          lambda_d_factor: {$ref: "#/$defs/grid"}
      '^DIP-VAE-II( \(.+\))?$':
        type: object
        additionalProperties: false
        required: [lambda_od, lambda_d_factor]
        properties:
          lambda_od: {$ref: "#/$defs/grid"}
          lambda_d_factor: {$ref: "#/$defs/grid"}
  evaluation:
    type: object
    additionalProperties: false
    required: [seed, metric_samples, mig_bins, active_threshold, code, reconstruct_from,
               correlation, matching, dci_trees, prior_samples, traversal_values, traversal_range]
    properties:
      seed: {type: integer, minimum: 0}
      metric_samples: {type: integer, minimum: 10, description: Subsample size for MIG and DCI.}
      mig_bins: {type: integer, minimum: 2}
      active_threshold:
        type: number
        exclusiveMinimum: 0
        description: >
          A latent is active where the variance of its mean mu over the test split exceeds this
          (active_units, mean_corr_active); 0.01 is the usual criterion.
      code:
        enum: [mu, z]
        description: The code every metric reads, the posterior mean mu or a sample z of it.
      reconstruct_from:
        enum: [mu, z]
        description: What the reconstruction MAE and kinematic error decode, mu or a sample z.
      correlation:
        enum: [pearson, spearman]
        description: The |correlation| of factors and latents in corr_matrix and the mean_corr measures.
      matching:
        enum: [assignment, best, probe]
        description: >
          How mean_corr pairs factors with latents: the optimal one-to-one assignment (the MCC),
          each factor's best latent (a latent may serve several), or a linear regression on every
          latent (probe: the |r| of prediction and factor, probe_corr). Every row has probe_corr
          besides, whatever this says.
      dci_trees: {type: integer, minimum: 1}
      prior_samples: {type: integer, minimum: 1}
      traversal_values: {type: integer, minimum: 2}
      traversal_range: {type: number, exclusiveMinimum: 0}
  sensitivity:
    type: object
    additionalProperties: false
    description: >
      The sensitivity study (configs/sensitivity.yaml): for each choice named, the alternative
      values to run, one choice varied at a time against the config's own (the baseline). A
      training choice trains every run again per value; an evaluation choice re-scores the
      baseline's runs. Empty for none.
    properties:
      normalisation: {type: array, uniqueItems: true, items: {enum: [standardise, minmax, none]}}
      reconstruction: {type: array, uniqueItems: true, items: {enum: [sum, mean]}}
      decov_on: {type: array, uniqueItems: true, items: {enum: [z, mu]}}
      reconstruction_weight:
        {type: array, uniqueItems: true, items: {type: number, exclusiveMinimum: 0}}
      code: {type: array, uniqueItems: true, items: {enum: [mu, z]}}
      reconstruct_from: {type: array, uniqueItems: true, items: {enum: [mu, z]}}
      correlation: {type: array, uniqueItems: true, items: {enum: [pearson, spearman]}}
      matching: {type: array, uniqueItems: true, items: {enum: [assignment, best, probe]}}
  references:
    type: object
    additionalProperties: false
    required: [encoders, fit_samples]
    properties:
      encoders:
        type: array
        uniqueItems: true
        items: {enum: [pca, pca_joints, ica, ica_joints, random]}
        description: >
          Reference encoders (armvae.references), each fitted on the training split and scored with
          every metric: PCA or FastICA of every channel or of the joint angles, random codes.
      fit_samples:
        type: integer
        minimum: 100
        description: At most this many training trajectories (a seeded subsample) fit each one.
  figures:
    type: object
    additionalProperties: false
    required: [seed, examples, selected, width]
    properties:
      width:
        enum: [column, page]
        description: >
          The width figures 1, 2, 3 and 5 (those a paper prints) are drawn at: a two-column
          paper's column (3.5 in) or its page (7 in), every text at least 7 pt either way.
          Changing it redraws only those figures' jobs. Figure 4 and the curves are a page wide.
      selected:
        type: array
        minItems: 1
        items: {type: array, items: {type: number, minimum: 0}, minItems: 2, maxItems: 2}
        description: "[beta, gamma] of the models drawn in figure 5 and the training curves."
      seed: {type: integer, minimum: 0, description: Seed that picks the trajectories drawn.}
      examples: {type: integer, minimum: 1, description: Trajectories drawn per split in figure 1.}
