"""Rule `train`: train one run of the grid on its variant's dataset."""

from pathlib import Path

from armvae.dataset import load
from armvae.training import train
from armvae.workflow import logged

sm = snakemake  # noqa: F821 (injected by Snakemake)
with logged(sm.log[0]):
    data = load(Path(sm.input.meta).parent)
    summary = train(
        sm.params.run,
        data,
        {"model": sm.output.model, "history": sm.output.history, "summary": sm.output.summary},
        Path(sm.params.resume),
        config_name=sm.params.config_name,
        threads=sm.threads,
    )
    print(
        f"{summary['status']} after {summary['epochs_completed']} epochs "
        f"({summary['train_seconds']:.1f} s on {summary['device']})"
    )
