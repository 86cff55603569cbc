"""The CPU of a command's own process, apart from its children's (armvae.records.process)."""

import os
import sys

from armvae.records.process import own_cpu, watch

BURN = "import time\nt = time.process_time()\nwhile time.process_time() - t < {s}: pass\n"


def test_a_process_that_computes_is_charged_its_own_cpu():
    usage = watch([sys.executable, "-c", BURN.format(s=1.0)], every=0.1)
    assert usage.returncode == 0
    assert 0.8 <= usage.cpu <= usage.wall + 0.1  # at most the last 0.1 s unseen
    assert 0 < usage.share <= 1.1 and usage.peak_threads >= 1


def test_the_cpu_of_its_children_is_not_its_own():
    """What lets the scheduler's CPU be told apart from that of the jobs it starts."""
    child = f"{sys.executable} -c '{BURN.format(s=1.0)}'"
    usage = watch(["sh", "-c", f"{child}; true"], every=0.1)
    assert usage.returncode == 0 and usage.wall >= 1.0
    assert usage.cpu < 0.2


def test_a_failing_command_gives_its_exit_code():
    assert watch([sys.executable, "-c", "raise SystemExit(3)"]).returncode == 3


def test_own_cpu_reads_this_process():
    seconds, threads = own_cpu(os.getpid())
    assert seconds > 0 and threads >= 1
