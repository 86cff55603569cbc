"""The model families (docs/method.md §5), one module each, and their catalogue.

A family is a named grid over one objective's hyper-parameters. Adding one is a module that
defines its objective and its ``FAMILIES``, and one line below (docs/workflow.md, "Adding a
family"); the schema, the run names, the loss and the tables read them from here.
"""

import re

from . import ae, dipvae, tcvae, vae
from .base import Family, Objective, grid_points

FAMILIES: tuple[Family, ...] = (*ae.FAMILIES, *vae.FAMILIES, *tcvae.FAMILIES, *dipvae.FAMILIES)
BY_NAME = {f.name: f for f in FAMILIES}
OBJECTIVES = {f.objective.prefix: f.objective for f in FAMILIES}
AE, VAE = ae.AE, vae.VAE  # the baseline, and the paper's objective of (beta, gamma)
# Every hyper-parameter by name, the paper's beta and gamma first: metrics columns, figure axes
HYPER_NAMES = tuple(dict.fromkeys(h.name for o in OBJECTIVES.values() for h in o.hyper))


def family(name: str) -> Family:
    """The family of a config's ``families`` key: a name of the catalogue, or one followed by a
    label of its own in parentheses ("beta-Decorr VAE (beta 100)"), a sub-grid kept apart."""
    base = re.sub(r" \(.+\)$", "", name)
    if base not in BY_NAME:
        raise ValueError(f"family {name!r} is not in the catalogue: one of {list(BY_NAME)}")
    return BY_NAME[base]


def objective(prefix: str) -> Objective:
    return OBJECTIVES[prefix]


__all__ = [
    "AE",
    "BY_NAME",
    "FAMILIES",
    "HYPER_NAMES",
    "OBJECTIVES",
    "VAE",
    "Family",
    "family",
    "grid_points",
]
