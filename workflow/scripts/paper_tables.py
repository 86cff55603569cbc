"""Rule `paper_tables`: the paper's Table 1 beside this run, and the paper's claims judged on it."""

from pathlib import Path

from armvae.paper import write_paper_tables
from armvae.results import load_runs
from armvae.workflow import logged

with logged(snakemake.log[0]):
    out = snakemake.output
    write_paper_tables(
        load_runs(snakemake.input.runs),
        snakemake.params.variant,
        Path(out.comparison).with_suffix(""),
        Path(out.claims).with_suffix(""),
    )
    print(f"{out.comparison_md}, {out.claims_md}")
