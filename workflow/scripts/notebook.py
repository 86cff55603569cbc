"""Every notebook rule: execute its notebook with papermill, the rule's params as the notebook's
parameters (so that the report lists them by name), the kernel in the executed notebook's folder
(its paths are relative to it, so that the executed copy can be run again where it lies)."""

import logging
from pathlib import Path

import nbformat
import papermill

from armvae.files import replacing
from armvae.workflow import logged

with logged(snakemake.log[0]):
    logging.basicConfig(level=logging.INFO, format="%(asctime)s %(message)s")  # cell by cell
    executed = Path(snakemake.output.notebook)
    notebook = papermill.execute_notebook(  # kept in memory: papermill would save as it goes
        snakemake.input.notebook,
        None,
        parameters=dict(snakemake.params.items()),
        kernel_name="python3",
        progress_bar=False,
        cwd=executed.parent,
    )
    notebook.metadata.papermill.output_path = str(executed)
    with replacing(executed) as tmp:  # written whole, under its name only when complete
        nbformat.write(notebook, tmp)
