"""What a command's own process costs, apart from the children it starts: the CPU seconds of
``snakemake`` itself (its scheduling, every thread of it) beside those of the jobs it runs, which
no ``benchmark:`` file records. Read from ``/proc`` (Linux), sampled while the command runs.
"""

import os
import subprocess
import time
from dataclasses import dataclass
from pathlib import Path

TICKS = os.sysconf("SC_CLK_TCK") if hasattr(os, "sysconf") else 100


@dataclass(frozen=True)
class Usage:
    """A finished command: its exit code, wall seconds, the CPU seconds of its own process (user
    and system, all its threads; not its children's) and the most threads it had at once."""

    returncode: int
    wall: float
    cpu: float
    peak_threads: int

    @property
    def share(self) -> float:
        """Its own CPU as a share of one core over its wall time."""
        return self.cpu / self.wall if self.wall else 0.0


def own_cpu(pid: int) -> tuple[float, int]:
    """CPU seconds of process ``pid`` itself so far, and its live threads (/proc/<pid>/stat)."""
    text = Path(f"/proc/{pid}/stat").read_text()
    fields = text[text.rindex(")") + 2 :].split()  # after "pid (name) ", field 3 on
    utime, stime, threads = int(fields[11]), int(fields[12]), int(fields[17])
    return (utime + stime) / TICKS, threads


def watch(command: list[str], every: float = 0.5, **popen: object) -> Usage:
    """Run ``command`` to its end, sampling its own CPU every ``every`` seconds; the last sample
    before it exits stands for the whole (at most ``every`` seconds of it unseen)."""
    start = time.perf_counter()
    process = subprocess.Popen(command, **popen)  # type: ignore[call-overload]
    cpu, peak = 0.0, 0
    while process.poll() is None:
        try:
            cpu, threads = own_cpu(process.pid)
        except (FileNotFoundError, ProcessLookupError, ValueError, IndexError):
            break  # exited between poll and read
        peak = max(peak, threads)
        time.sleep(every)
    returncode = process.wait()
    return Usage(returncode, time.perf_counter() - start, cpu, peak)
