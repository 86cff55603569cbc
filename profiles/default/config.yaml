# The workflow profile that Snakemake reads by itself for every `snakemake` run of this workflow
# (one named by --workflow-profile replaces it; profiles/slurm carries the same setting).
#
# Snakemake 9's scheduler starts a one-timespan timer at the end of every scheduling pass that
# waits, whose firing makes another pass; every finished job adds one more such chain, so with
# Snakemake's default limit (100 jobs a second) its own CPU grows with the square of the jobs done
# (docs/snakemake-scheduler.md; benchmarks/scheduler_cpu.py measures it). The
# same rate over a window ten times as long fires those timers ten times less often. The price: a
# run returns up to one window after its last job, while the last timers run out.
max-jobs-per-timespan: 1000/10s

# After the Snakemake process itself was killed, the same command goes on (docs/reliability.md):
# a job it never saw end is run again (a training job resumes from its checkpoint, after its
# last epoch where the job had ended by itself), and the Snakefile removes the lock it left.
rerun-incomplete: true
