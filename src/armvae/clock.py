"""Time as a person reads it, in the training logs and in ``python -m armvae status``."""

import time


def duration(seconds: float) -> str:
    """A span of time, rounded to what matters: ``40 s``, ``12 min``, ``2.5 h``."""
    if seconds < 90:
        return f"{seconds:.0f} s"
    if seconds < 90 * 60:
        return f"{seconds / 60:.0f} min"
    return f"{seconds / 3600:.1f} h"


def stamp(now: float | None = None) -> str:
    """The local time of a log line, to the second: ``2026-12-20 02:31:05``."""
    return time.strftime("%Y-%m-%d %H:%M:%S", time.localtime(now))
