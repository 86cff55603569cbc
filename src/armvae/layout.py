"""Where the study's files are, by name. Standard library only: the Snakefile reads these in
whatever environment runs Snakemake (with `--software-deployment-method conda`, one without numpy).
"""

from pathlib import Path
from typing import NamedTuple

DATASET_ARRAYS = ("train", "test", "train_factors", "test_factors")  # each a .npy file
DATASET_FILES = tuple(f"{name}.npy" for name in DATASET_ARRAYS) + ("meta.json",)
RUN_FOLDER = "{variant}/{model}/seed{seed}"  # a run's folder, below the results' runs/
REFERENCE_METRICS = "{variant}/{reference}/metrics.json"  # below the results' references/


class RunFiles(NamedTuple):
    """A run's files: its three training outputs, its metrics, and the resume checkpoint and the
    training lock (not declared outputs, so that Snakemake leaves them to a restarted job)."""

    model: Path
    history: Path
    summary: Path
    metrics: Path
    resume: Path
    lock: Path  # held by the one process that trains the run

    def setting_metrics(self, setting: str) -> Path:
        """The metrics of the run scored in an evaluation setting of the sensitivity study."""
        return self.metrics.with_name(f"metrics_{setting}.json")

    @classmethod
    def in_folder(cls, folder) -> "RunFiles":
        folder = Path(folder)
        names = ("model.pt", "history.csv", "run.json", "metrics.json", "resume.pt", "train.lock")
        return cls(*(folder / name for name in names))
