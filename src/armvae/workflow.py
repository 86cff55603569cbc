"""Glue for the Snakemake scripts: logging into the job's log file.

Snakemake deletes a job's log before it runs the job again, so that of a job still running when
its Snakemake was killed (armvae.recovery) would be lost, written on under no name: while a job
runs, its log has a second name by its process, kept where the job outlives its Snakemake."""

import contextlib
import os
import sys
import traceback
from collections.abc import Iterator
from pathlib import Path

from .recovery import snakemake_gone


def process_log(log: Path | str, pid: int | str | None = None) -> Path:
    """The second name of a job's log by the process that writes it (``seed0.log`` ->
    ``seed0.pid123.log``)."""
    return Path(log).with_suffix(f".pid{pid or os.getpid()}.log")


@contextlib.contextmanager
def second_name(log: Path | str) -> Iterator[None]:
    """Give ``log`` its ``process_log`` name while the block runs, and after it where this
    process has outlived its Snakemake (or where it is killed: nothing removes it then)."""
    name = process_log(log)
    name.unlink(missing_ok=True)  # an earlier process's of the same id
    with contextlib.suppress(OSError):  # a file system without hard links: it keeps one name
        os.link(log, name)
    try:
        yield
    finally:
        if not snakemake_gone():
            name.unlink(missing_ok=True)


@contextlib.contextmanager
def logged(path: Path | str) -> Iterator[None]:
    """Send stdout, stderr (progress bars, and what child processes such as a notebook's kernel
    write to the same file descriptors) and any traceback to the job's ``log:`` file."""
    sys.stdout.flush()
    sys.stderr.flush()
    terminal = {fd: os.dup(fd) for fd in (1, 2)}
    with open(path, "w", buffering=1) as log, second_name(path):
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
