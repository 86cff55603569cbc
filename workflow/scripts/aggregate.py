"""Rule `aggregate`: every run's metrics in one JSON list, and its scalars in one CSV table."""

from armvae.files import replacing, write_json
from armvae.table import aggregate, scalar_table
from armvae.workflow import logged

with logged(snakemake.log[0]):
    results = aggregate(snakemake.input)
    table = scalar_table(results)
    with replacing(snakemake.output.table) as tmp:
        table.to_csv(tmp, index=False)
    write_json(results, snakemake.output.runs)
    print(
        f"{len(table)} runs ({(table['status'] == 'completed').sum()} completed) -> "
        f"{snakemake.output.table}, {snakemake.output.runs}"
    )
