"""Rule `results_table`: Table 1 of one variant as CSV, Markdown, LaTeX and HTML, and its rows
with the field's standard scores."""

from pathlib import Path

from armvae.evaluate.metrics_table import load_runs
from armvae.report.table1 import write_standard, write_table1
from armvae.workflow import logged

with logged(snakemake.log[0]):
    runs = load_runs(snakemake.input.runs)
    table = write_table1(
        runs, snakemake.params.variant, Path(snakemake.output.table).with_suffix("")
    )
    write_standard(runs, snakemake.params.variant, Path(snakemake.output.standard).with_suffix(""))
    completed = table["note"].isna().sum()
    print(f"Table 1 ({snakemake.params.variant}): {len(table)} rows, {completed} with a run")
