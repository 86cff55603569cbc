"""Rule `evaluate`: every metric of one run on its variant's test split."""

from pathlib import Path

from armvae.dataset import load
from armvae.evaluation import evaluate
from armvae.files import write_json
from armvae.workflow import logged

with logged(snakemake.log[0]):
    params = snakemake.params.evaluation
    result = evaluate(
        snakemake.input.model,
        load(Path(snakemake.input.meta).parent),
        params["settings"],
        params["families"],
    )
    write_json(result, snakemake.output.metrics)
    print(
        f"{result['variant']}/{result['model']}/seed{result['seed']}: {result['status']}, "
        f"mean_corr {result.get('mean_corr')}, recon_mae {result.get('recon_mae')}"
    )
