"""Rule `aggregate`: one row per run, every scalar metric, in one CSV."""

from armvae.evaluation import aggregate
from armvae.files import replacing
from armvae.workflow import logged

sm = snakemake  # noqa: F821 (injected by Snakemake)
with logged(sm.log[0]):
    table = aggregate(sm.input)
    with replacing(sm.output[0]) as tmp:
        table.to_csv(tmp, index=False)
    print(f"{len(table)} runs ({(table['status'] == 'completed').sum()} completed) -> {sm.output[0]}")
