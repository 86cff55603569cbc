"""After the Snakemake process itself was killed (docs/reliability.md): the same command recovers.

A killed Snakemake leaves its lock on the working folder, and the jobs it had started run on by
themselves. Each Snakemake of this workflow holds an instance lock for its whole life (an flock,
which the kernel releases however the process ends), so that the next one can tell a lock left
by a dead Snakemake, which it removes as ``--unlock`` would, from a running one's, which it
leaves. Each job learns which Snakemake started it (``SNAKEMAKE``): a training job that outlives
it keeps the run's final resume checkpoint, so that the job Snakemake runs again, never having
seen that one end, resumes after the last epoch and trains nothing. Standard library only.
"""

import fcntl
import os
import shutil
import socket
from pathlib import Path
from typing import IO

SNAKEMAKE = "ARMVAE_SNAKEMAKE"  # "host:pid" of the Snakemake that runs the jobs
INSTANCE_LOCK = Path(".snakemake/armvae-instance.lock")  # held by each Snakemake for its life
SNAKEMAKE_LOCKS = Path(".snakemake/locks")  # Snakemake's own lock on the folder (its --unlock's)
_HELD: list[IO[str]] = []  # the instance lock's open file, kept open for the life of the process


def mark_snakemake() -> None:
    """Tell the jobs that this Snakemake process starts which one it is (they inherit it)."""
    os.environ[SNAKEMAKE] = f"{socket.gethostname()}:{os.getpid()}"


def ended(pid: int) -> bool:
    """Whether process ``pid`` has ended (or is a zombie that its parent has not reaped)."""
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return True
    except PermissionError:
        return False
    try:
        state = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
    except (OSError, IndexError):
        return False
    return state == "Z"


def snakemake_gone() -> bool:
    """Whether the Snakemake that started this job has ended: False where that is not known (a
    job run by hand, or on another machine than its Snakemake, as a cluster runs it)."""
    host, _, pid = os.environ.get(SNAKEMAKE, "").rpartition(":")
    return host == socket.gethostname() and pid.isdigit() and ended(int(pid))


def sole_instance(lock: Path = INSTANCE_LOCK) -> bool:
    """Take the instance lock for the life of this process: False where another Snakemake of
    this workflow holds it (it is running in this working folder)."""
    lock.parent.mkdir(parents=True, exist_ok=True)
    # held open for the life of the process; not inherited by its jobs (PEP 446)
    handle = open(lock, "a")  # noqa: SIM115
    try:
        fcntl.flock(handle, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except BlockingIOError:
        handle.close()
        return False
    _HELD.append(handle)
    return True


def remove_stale_locks(locks: Path = SNAKEMAKE_LOCKS) -> bool:
    """Remove the lock that a killed Snakemake left on the folder; only for the sole instance,
    whose lock says that no other Snakemake is running here. Whether there was one."""
    if not any(locks.glob("*.lock")):
        return False
    shutil.rmtree(locks)
    return True
