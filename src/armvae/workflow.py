"""Glue for the Snakemake scripts: logging into the job's log file."""

import contextlib
import os
import sys
import traceback
from collections.abc import Iterator
from pathlib import Path


@contextlib.contextmanager
def logged(path: Path | str) -> Iterator[None]:
    """Send stdout, stderr (progress bars, and what child processes such as a notebook's kernel
    write to the same file descriptors) and any traceback to the job's ``log:`` file."""
    sys.stdout.flush()
    sys.stderr.flush()
    terminal = {fd: os.dup(fd) for fd in (1, 2)}
    with open(path, "w", buffering=1) as log:
        for fd in terminal:
            os.dup2(log.fileno(), fd)
        try:
            with contextlib.redirect_stdout(log), contextlib.redirect_stderr(log):
                yield
        except BaseException:
            traceback.print_exc(file=log)
            os.write(terminal[2], f"error: see {path}\n".encode())
            raise
        finally:
            log.flush()
            for fd, saved in terminal.items():
                os.dup2(saved, fd)
                os.close(saved)
