"""The report's landing page: the workflow's description, then what this study found (the
paper's claims judged on it, the baselines' headline numbers beside the paper's) and which commit
and date made it. Written by rule ``report_landing`` when the tables exist; the Snakefile gives it
to ``snakemake --report`` in place of the bare description.
"""

import pandas as pd

from .render import LABELS

HEADLINE = ("recon_mae", "kl_latent", "mean_corr", "probe_corr")  # the baselines' numbers shown
FINDINGS = ".. findings"  # the description's line (an rst comment) that the findings replace


def rst_text(text: object) -> str:
    """Plain text safe inside reStructuredText: no substitution (|x|), emphasis or literal."""
    out = str(text)
    for char in "\\|*`_":
        out = out.replace(char, "\\" + char)
    return out


def claims_section(claims: pd.DataFrame) -> list[str]:
    """A bullet per claim: its name, verdict and what was measured."""
    return [
        f"- {rst_text(row.claim)}: **{rst_text(row.verdict)}** ({rst_text(row.measured)})"
        for row in claims.itertuples()
    ]


def headline_section(paper: pd.DataFrame) -> list[str]:
    """A bullet per baseline (the AE, the VAE (1, 0)): each headline metric, run against paper."""
    lines = []
    for row in paper[paper["selection"] == "baseline"].to_dict("records"):
        pair = "" if pd.isna(row["beta"]) else f" ({row['beta']:g}, {row['gamma']:g})"
        name = f"{row['model']}{pair}"
        values = [
            f"{LABELS[m]} {row[f'{m}_run']:.3g} (paper {row[f'{m}_paper']:.3g})"
            for m in HEADLINE
            if pd.notna(row.get(f"{m}_run")) and pd.notna(row.get(f"{m}_paper"))
        ]
        lines.append(f"- {rst_text(name)}: " + "; ".join(rst_text(v) for v in values))
    return lines


def landing(
    description: str,
    findings: dict[str, tuple[pd.DataFrame, pd.DataFrame]],
    config_name: str,
    commit: str,
    date: str,
    category: str,
) -> str:
    """The description, then per variant (``findings``: variant -> (claims, paper table)) the
    claims and the headline numbers, with the config, commit and date, and the report's
    ``category`` that holds the tables."""
    lines = ["What this study found", "---------------------", ""]
    lines.append(
        f"Config ``{rst_text(config_name)}``, made at commit ``{commit}`` on {date}. The tables "
        f"behind these lines: {rst_text(category)}, first in the menu."
    )
    for variant, (claims, paper) in findings.items():
        lines += ["", f"**{variant}: the paper's claims**", "", *claims_section(claims)]
        lines += ["", f"**{variant}: the baselines beside the paper**", ""]
        lines += headline_section(paper)
    before, marker, after = description.partition(FINDINGS)
    if not marker:
        raise ValueError(f"the description has no line {FINDINGS!r} to put the findings at")
    rest = after.split("\n", 1)[1] if "\n" in after else ""
    return before + "\n".join(lines) + "\n\n" + rest
