"""Glue for the Snakemake scripts: logging into the job's log file."""

import contextlib
import sys
import traceback


@contextlib.contextmanager
def logged(path):
    """Send stdout, stderr (progress bars included) and any traceback to the job's ``log:`` file."""
    with (
        open(path, "w", buffering=1) as log,
        contextlib.redirect_stdout(log),
        contextlib.redirect_stderr(log),
    ):
        try:
            yield
        except BaseException:
            traceback.print_exc(file=log)
            print(f"error: see {path}", file=sys.__stderr__)
            raise
