"""Rule `results_table`: Table 1 of one variant as CSV, Markdown, LaTeX and HTML."""

from pathlib import Path

from armvae.evaluate.metrics_table import load_runs
from armvae.report.table1 import write_table1
from armvae.workflow import logged

with logged(snakemake.log[0]):
    table = write_table1(
        load_runs(snakemake.input.runs),
        snakemake.params.variant,
        Path(snakemake.output.table).with_suffix(""),
    )
    completed = table["note"].isna().sum()
    print(f"Table 1 ({snakemake.params.variant}): {len(table)} rows, {completed} with a run")
