# Snakemake workflow profile: every job of the study as a SLURM job, through
# snakemake-executor-plugin-slurm (`pip install -e ".[slurm]"`). docs/cluster.md:
#
#   snakemake --workflow-profile profiles/slurm --configfile configs/paper.yaml
#
# Sized for the paper scale (configs/paper.yaml: N = 1e6, 100 epochs) from this project's
# benchmarks (docs/benchmarks.md: a paper-scale epoch of a compiled bf16 training job on one core
# with AMX; a node without fast bf16 trains in fp32, several times as long); in memory a job holds
# both splits as float32 (2.4 GB for 3d). Smaller scales fit the same requests with room to spare.
# At your site, set the partition and account below.
executor: slurm
jobs: 100                  # SLURM jobs queued at once
latency-wait: 60           # seconds to wait for a job's outputs on a shared file system
rerun-incomplete: true     # a job SLURM killed part-way is run again (training resumes)
keep-going: true           # one failed job does not stop the independent ones
max-jobs-per-timespan: 1000/10s  # as profiles/default: the scheduler's timers fire 10 x less
default-resources:
  runtime: 30              # minutes
  mem_mb: 4000
  # slurm_partition: cpu       # your site's partition (sinfo lists them)
  # slurm_account: my_group    # or pass --slurm-no-account where none is needed
set-resources:
  dataset:                 # 1e6 trajectories, written chunk by chunk
    runtime: 15
    mem_mb: 2000
  train:                   # one run of 100 epochs on one core, bf16 or fp32 (3d)
    runtime: 300
    mem_mb: 8000
    gpu: 0                 # 1: one GPU per training job (the job then picks CUDA by itself);
    # gpu_model: a100      # add the GPU partition as slurm_partition if your site has one
  evaluate:                # metrics on 10,000 test trajectories, the test split encoded whole
    runtime: 60
    mem_mb: 8000
