"""The report's landing page: the workflow's description with one paragraph of what this study
found (how many of the paper's claims hold, fail or are not resolved on each variant) and which
commit and date made it. Short, so that the report's first view shows it whole: the claims and
the comparisons are entries of their own. Written by rule ``report_landing`` when the tables
exist; the Snakefile gives it to ``snakemake --report`` in place of the bare description.
"""

import pandas as pd

from .claims import VERDICTS

FINDINGS = ".. findings"  # the description's line (an rst comment) that the findings replace
PLURALS = {"holds": "hold", "fails": "fail"}  # the other verdicts read alike for several


def rst_text(text: object) -> str:
    """Plain text safe inside reStructuredText: no substitution (|x|), emphasis or literal."""
    out = str(text)
    for char in "\\|*`_":
        out = out.replace(char, "\\" + char)
    return out


def tally(claims: pd.DataFrame) -> str:
    """How the claims of one variant came out: ``2 hold, 2 fail, 3 not resolved``; a verdict
    that is not a claim's is refused (a table of another kind)."""
    counts = claims["verdict"].value_counts()
    unknown = sorted(set(counts.index) - set(VERDICTS))
    if unknown:
        raise ValueError(f"claims with verdicts {unknown}: expected one of {list(VERDICTS)}")
    return ", ".join(
        f"{n} {verdict if n == 1 else PLURALS.get(verdict, verdict)}"
        for verdict in VERDICTS
        if (n := int(counts.get(verdict, 0)))
    )


def landing(
    description: str,
    findings: dict[str, pd.DataFrame],
    config_name: str,
    commit: str,
    date: str,
    category: str,
) -> str:
    """The description with, at its marker, per variant (``findings``: variant -> its claims
    table) the tally of the paper's claims, the config, commit and date, and the report's
    ``category`` that holds the claims."""
    tallies = "; ".join(
        f"on {rst_text(v)} {tally(claims)} of {len(claims)}" for v, claims in findings.items()
    )
    paragraph = (
        f"**Found**: of the paper's claims, judged against the seed spread, {tallies} "
        f"(*{rst_text(category)}*, first in the menu). Made from config "
        f"{rst_text(config_name)} at commit {rst_text(commit[:12])} on {date}."
    )
    before, marker, after = description.partition(FINDINGS)
    if not marker:
        raise ValueError(f"the description has no line {FINDINGS!r} to put the findings at")
    rest = after.split("\n", 1)[1] if "\n" in after else ""
    return before + paragraph + "\n" + rest
