"""Rule `families_table`: the paper's families beside the field's, one variant."""

from pathlib import Path

from armvae.evaluate.metrics_table import load_runs
from armvae.report.families import write_families
from armvae.workflow import logged

with logged(snakemake.log[0]):
    table = write_families(
        load_runs(snakemake.input.runs),
        snakemake.params.variant,
        Path(snakemake.output.table).with_suffix(""),
    )
    print(f"families ({snakemake.params.variant}): {table['family'].nunique()} families")
