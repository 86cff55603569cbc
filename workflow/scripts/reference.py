"""Rule `reference`: one reference encoder, fitted on the training split and scored like a run."""

from pathlib import Path

from armvae.data.dataset import load
from armvae.evaluate.references import evaluate_reference
from armvae.files import write_json
from armvae.workflow import logged

with logged(snakemake.log[0]):
    params = snakemake.params.reference
    rows = evaluate_reference(
        params["name"],
        load(Path(snakemake.input.meta).parent),
        params["settings"],
        latent_dim=params["latent_dim"],
        fit_samples=params["fit_samples"],
        normalisation=params["normalisation"],
        config_name=snakemake.params.config_name,
    )
    write_json(rows, snakemake.output.metrics)
    (result,) = rows
    print(
        f"{result['variant']}/{result['model']}: mean_corr {result['mean_corr']:.3f}, "
        f"recon_mae {result['recon_mae']:.3f}"
    )
