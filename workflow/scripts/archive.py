"""Rule `archive`: the finished study as data in the repository (armvae.records.archive)."""

from armvae.records.archive import Machine, Study, commit_of, now, write_archive
from armvae.workflow import logged

with logged(snakemake.log[0]):
    config = snakemake.params.config
    commit = commit_of(snakemake.params.checkout, ignoring=snakemake.output[0])
    study = Study(config["name"], config, commit, now(), Machine.this())
    metrics = [snakemake.input.metrics, *snakemake.input.sensitivity]
    write_archive(
        snakemake.output[0], study, snakemake.input.tables, snakemake.input.figures, metrics
    )
    print(f"archived {study.name} ({study.commit}, {study.machine.cpu}) in {snakemake.output[0]}")
