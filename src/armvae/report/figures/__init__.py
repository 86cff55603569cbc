"""The study's figures, a module each (docs/workflow.md "Adding a figure"): its ``NAME``, the
key the notebooks and the workflow's rules know it by; its ``FILE``, the name of its files below
the results' figures/ folder without their extension (a pattern of the fields that tell its
files apart: the variant, the model, the family), which both the notebook that saves the figure
(armvae.layout.output_stem) and the rule that declares it (workflow/rules/common.smk's
``figure(name)``) read from here; and its ``draw(...)``, which returns the figure, drawn in the
one style of ``style``. What several figures draw alike is in ``panels``.

This module is the catalogue: every figure is listed here, once.
"""

from . import (
    arm,
    budget,
    correlations,
    families,
    metric_curves,
    reconstructions,
    sensitivity,
    sweeps,
    training_curves,
    trajectories,
    trajectory_panels,
    traversal_animation,
    traversals,
)

# saved by a notebook as .png and .pdf
SAVED = (
    trajectories,
    arm,
    correlations,
    sweeps,
    traversals,
    reconstructions,
    training_curves,
    metric_curves,
    sensitivity,
    budget,
    families,
)
ANIMATED = (traversal_animation,)  # saved as an animated PNG
SHOWN = (trajectory_panels,)  # only shown, in the explore notebook: no FILE
FIGURES: dict[str, str] = {m.NAME: m.FILE for m in SAVED}
ANIMATIONS: dict[str, str] = {m.NAME: m.FILE for m in ANIMATED}
