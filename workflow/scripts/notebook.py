"""Every notebook rule: execute its notebook with papermill, the rule's params as the notebook's
parameters (so that the report lists them by name), the kernel in the executed notebook's folder
(its paths are relative to it, so that the executed copy can be run again where it lies)."""

import logging
from pathlib import Path

import papermill

from armvae.workflow import logged

with logged(snakemake.log[0]):
    logging.basicConfig(level=logging.INFO, format="%(asctime)s %(message)s")  # cell by cell
    executed = Path(snakemake.output.notebook)
    papermill.execute_notebook(
        snakemake.input.notebook,
        executed,
        parameters=dict(snakemake.params.items()),
        kernel_name="python3",
        progress_bar=False,
        cwd=executed.parent,
    )
