"""How far a study is, from its files alone (``python -m armvae status``): which runs are trained,
which are training (epochs done of total, the last epoch's seconds, the time left), which have not
started, which are scored, about how long the rest of the training takes, and the best scored
run so far by each of the paper's columns. It reads what
Snakemake's jobs write (history.csv after every epoch, model.pt and metrics.json at the end), so
it works while the study runs, and on a cluster's shared results folder too.
"""

import json
import math
import statistics
import time
from dataclasses import dataclass
from pathlib import Path

import pandas as pd

from .clock import duration
from .evaluate.catalogue import METRICS
from .layout import RunFiles
from .study import BASELINE, Run, expand_runs


@dataclass(frozen=True)
class RunState:
    """One run as its files say: its epochs done (0 before the first), whether it is trained
    and scored, its last epoch's seconds (None before one), and when its history last changed."""

    run: Run
    epochs_done: int
    trained: bool
    scored: bool
    last_epoch_seconds: float | None
    updated: float | None  # when history.csv last changed (time.time()'s clock)

    @property
    def in_progress(self) -> bool:
        return not self.trained and self.epochs_done > 0

    @property
    def seconds_left(self) -> float | None:
        """The epochs still to do at the last epoch's pace."""
        if self.last_epoch_seconds is None:
            return None
        return (self.run.epochs - self.epochs_done) * self.last_epoch_seconds


def run_state(run: Run, runs_folder: Path) -> RunState:
    files = RunFiles.in_folder(runs_folder / run.folder)
    epochs, last, updated = 0, None, None
    if files.history.exists():
        history = pd.read_csv(files.history)
        if len(history):
            epochs = int(history["epoch"].iloc[-1])
            seconds = history["seconds"].to_numpy(float)
            last = float(seconds[-1] - (seconds[-2] if len(seconds) > 1 else 0.0))
            updated = files.history.stat().st_mtime
    return RunState(run, epochs, files.model.exists(), files.metrics.exists(), last, updated)


def study_state(config: dict) -> list[RunState]:
    """Every run of the config's study, as its files under ``results/runs`` say."""
    runs_folder = Path(config["results"]) / "runs"
    return [run_state(run, runs_folder) for run in expand_runs(config)]


def report(states: list[RunState], config: dict, cores: int, now: float | None = None) -> str:
    """The status as text: counts, the runs in progress, and the training time left on
    ``cores`` cores (a run not started at the median pace per epoch of those that have one)."""
    now = time.time() if now is None else now
    trained = sum(s.trained for s in states)
    going = [s for s in states if s.in_progress]
    waiting = [s for s in states if not s.trained and not s.in_progress]
    scored = sum(s.scored for s in states)
    lines = [
        f"{config['results']} (config {config['name']}): {len(states)} runs, {trained} trained, "
        f"{len(going)} in progress, {len(waiting)} not started; {scored} of {len(states)} scored"
    ]
    if going:
        lines.append("in progress:")
        width = max(len(s.run.folder) for s in going)
        for s in going:
            left = s.seconds_left or 0.0
            ago = f", last epoch {duration(now - s.updated)} ago" if s.updated else ""
            lines.append(
                f"  {s.run.folder:<{width}}  epoch {s.epochs_done}/{s.run.epochs}  "
                f"{s.last_epoch_seconds:.3g} s/epoch  about {duration(left)} left{ago}"
            )
    paces = [s.last_epoch_seconds for s in states if s.last_epoch_seconds is not None]
    if waiting or going:
        if paces:
            pace = statistics.median(paces)
            work = sum(s.seconds_left or 0.0 for s in going)
            work += sum(s.run.epochs * pace for s in waiting)
            lines.append(
                f"training left: about {duration(work / cores)} on {cores} cores "
                f"({pace:.3g} s per epoch, the median so far)"
            )
        else:
            lines.append("training left: no epoch has finished yet to time the rest by")
    if len(states) - scored:
        lines.append(f"still to score: {len(states) - scored} runs, then the tables and figures")
    elif trained == len(states):
        lines.append("every run is trained and scored")
    return "\n".join(lines)


PAPER_COLUMNS = tuple(m for m in METRICS if m.paper == m.name)  # Table 1's, one entry each


def final_row(metrics: Path) -> dict | None:
    """A scored run's final, completed row of its metrics.json (None where it has none, or the
    file cannot be read: ``python -m armvae status`` names a damaged one below)."""
    try:
        rows = json.loads(metrics.read_text())
    except (OSError, ValueError):
        return None
    final = [r for r in rows if isinstance(r, dict) and r.get("final")]
    return final[-1] if final and final[-1].get("status") == "completed" else None


def best_so_far(states: list[RunState], runs_folder: Path) -> list[str]:
    """Per variant, the best scored run so far by each of the paper's columns, its end as the
    metric catalogue says: a first look while the study runs, before any table is made."""
    rows = [
        row
        for s in states
        if s.scored and s.run.setting == BASELINE
        if (row := final_row(RunFiles.in_folder(runs_folder / s.run.folder).metrics))
    ]
    lines = []
    width = max(len(m.label) for m in PAPER_COLUMNS)
    for variant in sorted({row["variant"] for row in rows}):
        mine = [row for row in rows if row["variant"] == variant]
        lines.append(f"best so far in {variant} ({len(mine)} scored):")
        for metric in PAPER_COLUMNS:
            scored = [r for r in mine if isinstance(r.get(metric.name), float | int)]
            scored = [r for r in scored if math.isfinite(r[metric.name])]
            if scored:
                pick = max if metric.higher_is_better else min
                best = pick(scored, key=lambda r: r[metric.name])
                lines.append(
                    f"  {metric.label:<{width}}  {best[metric.name]:.3g}  "
                    f"{best['model']} seed {best['seed']}"
                )
    return lines
