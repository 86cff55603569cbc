"""Disentangling VAEs on robot-arm trajectories: the library of the workflow and notebooks.

``armvae.load_run(folder)`` opens one trained run (armvae.explore). It is imported on first use,
so that importing a light module (armvae.layout, read by the Snakefile) does not load torch.
"""

__all__ = ["load_run"]


def __getattr__(name: str) -> object:
    if name == "load_run":
        from .explore import load_run

        return load_run
    raise AttributeError(f"module 'armvae' has no attribute {name!r}")
