"""Rule `train`: train one run of the grid on its variant's dataset."""

from pathlib import Path

from armvae.data.dataset import load
from armvae.layout import RunFiles
from armvae.study import Run
from armvae.train.loop import train
from armvae.workflow import logged

with logged(snakemake.log[0]):
    summary = train(
        Run.from_params(snakemake.params.run),
        load(Path(snakemake.input.meta).parent),
        RunFiles.in_folder(Path(snakemake.output.model).parent),
        config_name=snakemake.params.config_name,
        threads=snakemake.threads,
    )
    print(
        f"{summary['status']} after {summary['epochs_completed']} epochs "
        f"({summary['train_seconds']:.1f} s on {summary['device']})"
    )
