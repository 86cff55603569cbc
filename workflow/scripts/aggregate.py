"""Rule `aggregate`: every run's metrics in one JSON list, and its scalars in one CSV table."""

from armvae.evaluate.metrics_table import REFERENCE_FAMILY, aggregate, scalar_table
from armvae.files import replacing, write_json
from armvae.workflow import logged

with logged(snakemake.log[0]):
    results = aggregate(snakemake.input)
    table = scalar_table(results)
    with replacing(snakemake.output.table) as tmp:
        table.to_csv(tmp, index=False)
    write_json(results, snakemake.output.runs)
    final = table[table["final"]]
    runs = final[final["families"] != REFERENCE_FAMILY]
    print(
        f"{len(runs)} runs ({(runs['status'] == 'completed').sum()} completed), "
        f"{len(final) - len(runs)} reference encoders, {len(table) - len(final)} snapshots: "
        f"{len(table)} rows -> {snakemake.output.table}, {snakemake.output.runs}"
    )
