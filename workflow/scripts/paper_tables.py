"""Rule `paper_tables`: the paper's Table 1 beside this run, the paper's claims judged on it, and
the paper's beta-VAE points at matched latent KL."""

from pathlib import Path

from armvae.kl_matched import write_kl_matched
from armvae.paper import write_paper_tables
from armvae.results import load_runs
from armvae.workflow import logged

with logged(snakemake.log[0]):
    out = snakemake.output
    runs = load_runs(snakemake.input.runs)
    write_paper_tables(
        runs,
        snakemake.params.variant,
        Path(out.comparison).with_suffix(""),
        Path(out.claims).with_suffix(""),
    )
    write_kl_matched(runs, snakemake.params.variant, Path(out.kl_matched).with_suffix(""))
    print(f"{out.comparison_md}, {out.claims_md}, {out.kl_matched_md}")
