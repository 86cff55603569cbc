"""Rule `aggregate`: every run's metrics in one JSON list, and its scalars in one CSV table."""

from armvae.evaluation import aggregate, scalar_table
from armvae.files import replacing, write_json
from armvae.workflow import logged

sm = snakemake  # noqa: F821 (injected by Snakemake)
with logged(sm.log[0]):
    results = aggregate(sm.input)
    table = scalar_table(results)
    with replacing(sm.output.table) as tmp:
        table.to_csv(tmp, index=False)
    write_json(results, sm.output.runs)
    print(
        f"{len(table)} runs ({(table['status'] == 'completed').sum()} completed) -> "
        f"{sm.output.table}, {sm.output.runs}"
    )
