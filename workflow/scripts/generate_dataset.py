"""Rule `dataset`: generate one variant's trajectories into its dataset folder."""

from pathlib import Path

from armvae.data.dataset import DatasetSpec, generate
from armvae.workflow import logged

with logged(snakemake.log[0]):
    params = snakemake.params.spec
    spec = DatasetSpec(**{**params, "link_lengths": tuple(params["link_lengths"])})
    meta = generate(
        Path(snakemake.output.meta).parent,
        spec,
        config_name=snakemake.params.config_name,
        workers=snakemake.threads,
        progress=True,
    )
    print(
        f"wrote {meta['n_train']} train + {meta['n_test']} test {spec.variant} trajectories "
        f"(config {meta['config']}, seed {spec.seed})"
    )
