"""The study's figures, a module each (docs/workflow.md "Adding a figure"): its ``NAME``, the
key the notebooks and the workflow's rules know it by; its ``FILE``, the name of its files below
the results' figures/ folder without their extension (a pattern of the fields that tell its
files apart: the variant, the model, the family), which both the notebook that saves the figure
(armvae.layout.output_stem) and the rule that declares it (workflow/rules/common.smk's
``figure(name)``) read from here; and its ``draw(...)``, which returns the figure, drawn in the
one style of ``style``. What several figures draw alike is in ``panels``.

This module is the catalogue: every figure is listed here, once, by its module's name. Each
figure's NAME and FILE are the literals its module assigns, read from its source (as setuptools
reads a version) rather than by importing it: Snakemake reads the catalogue whenever it parses the
Snakefile, in every job of a cluster run too, and importing the figures would import matplotlib
and seaborn each time. A figure module is imported when first asked for (``figures.arm``, or
``from armvae.report.figures import arm``).
"""

import ast
import importlib
from pathlib import Path
from types import ModuleType

# saved by a notebook as .png and .pdf
SAVED = (
    "trajectories",
    "arm",
    "correlations",
    "sweeps",
    "traversals",
    "reconstructions",
    "training_curves",
    "metric_curves",
    "sensitivity",
    "budget",
    "families",
)
ANIMATED = ("traversal_animation",)  # saved as an animated PNG
SHOWN = ("trajectory_panels",)  # only shown, in the explore notebook: no FILE
SHARED = ("style", "panels")  # what the figures draw alike: no figure of their own


def declared(module: str) -> tuple[str, str | None]:
    """The NAME and FILE a figure module's source assigns, each a literal."""
    source = Path(__file__).with_name(f"{module}.py")
    values = {
        target.id: node.value
        for node in ast.parse(source.read_text(), str(source)).body
        if isinstance(node, ast.Assign)
        for target in node.targets
        if isinstance(target, ast.Name) and target.id in ("NAME", "FILE")
    }
    try:
        return ast.literal_eval(values["NAME"]), ast.literal_eval(values["FILE"])
    except (KeyError, ValueError) as err:
        raise ImportError(
            f"{source}: a figure module assigns NAME and FILE a literal each (a string; FILE "
            "None for a figure that is only shown)"
        ) from err


def saved_files(modules: tuple[str, ...]) -> dict[str, str]:
    """NAME -> FILE of figures the workflow saves, each of which must name its FILE."""
    files = dict(map(declared, modules))
    if unnamed := [name for name, file in files.items() if file is None]:
        raise ImportError(f"the saved figures {unnamed} name no FILE to save to")
    return {name: file for name, file in files.items() if file is not None}


FIGURES = saved_files(SAVED)
ANIMATIONS = saved_files(ANIMATED)


def __getattr__(name: str) -> ModuleType:
    """A figure module (or a shared one), imported when first asked for."""
    if name in (*SAVED, *ANIMATED, *SHOWN, *SHARED):
        return importlib.import_module(f"{__name__}.{name}")
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
