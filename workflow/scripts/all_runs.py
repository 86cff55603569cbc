"""Rule `all_runs_table`: every run of the study with every metric, browsable and as a CSV."""

from pathlib import Path

from armvae.evaluate.metrics_table import load_runs
from armvae.report.all_runs import write_all_runs
from armvae.workflow import logged

with logged(snakemake.log[0]):
    name = snakemake.params.config_name
    caption = (
        f"Every run of config {name}: its final model's metrics (docs/method.md section 6); "
        "a header sorts, the box searches every column"
    )
    table = write_all_runs(
        Path(snakemake.output.table).with_suffix(""), load_runs(snakemake.input.runs), caption
    )
    print(f"all runs: {len(table)} rows of {table['variant'].nunique()} variants")
