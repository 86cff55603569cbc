"""Rule `evaluate`: every metric of one run on its variant's test split."""

from pathlib import Path

from armvae.data.dataset import load
from armvae.evaluate.scoring import evaluate
from armvae.files import write_json
from armvae.workflow import logged

with logged(snakemake.log[0]):
    params = snakemake.params.evaluation
    rows = evaluate(
        snakemake.input.model,
        load(Path(snakemake.input.meta).parent),
        params["settings"],
        params["families"],
        params["setting"],
    )
    write_json(rows, snakemake.output.metrics)
    for row in rows:
        print(
            f"{row['variant']}/{row['model']}/seed{row['seed']} ({row['setting']}) "
            f"epoch {row['epoch']}: "
            f"{row['status']}, mean_corr {row.get('mean_corr')}, recon_mae {row.get('recon_mae')}"
        )
