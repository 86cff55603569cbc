"""Rule `paper_tables`: the paper's Table 1 beside this run, the paper's claims judged on it, and
the paper's beta-VAE points at matched latent KL."""

from pathlib import Path

from armvae.evaluate.metrics_table import load_runs
from armvae.report.claims import write_claims
from armvae.report.kl_matched import write_kl_matched
from armvae.report.paper import write_paper_table
from armvae.workflow import logged

with logged(snakemake.log[0]):
    out = snakemake.output
    runs = load_runs(snakemake.input.runs)
    variant = snakemake.params.variant
    write_paper_table(runs, variant, Path(out.comparison).with_suffix(""))
    write_claims(runs, variant, Path(out.claims).with_suffix(""))
    write_kl_matched(runs, variant, Path(out.kl_matched).with_suffix(""))
    print(f"{out.comparison_md}, {out.claims_md}, {out.kl_matched_md}")
