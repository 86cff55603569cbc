"""How every table of the study is written: its numbers as strings (mean ± std, bold, "–" where a
value is missing), and the strings as Markdown, LaTeX (booktabs) and an HTML page of its own that
the report shows inline; each file written whole, then renamed.
"""

import html
import re
from pathlib import Path

import pandas as pd

from ..evaluate import catalogue
from ..files import replacing

LABELS = catalogue.LABELS  # each metric's name in every table
HTML_STYLE = (
    "body{font-family:sans-serif;font-size:13px} table{border-collapse:collapse}"
    " th,td{padding:3px 8px;text-align:right} th{border-bottom:1px solid #444}"
    " td:nth-child(-n+2),th:nth-child(-n+2){text-align:left}"
    " th[colspan]{text-align:center} tr:nth-child(even){background:#f3f3f3}"
)


def tex(text: str) -> str:
    """Plain text made safe for LaTeX: its special characters escaped, ± and – spelled out."""
    for char in "\\_%&#":
        text = text.replace(char, "\\" + char if char != "\\" else "\\textbackslash{}")
    return text.replace("±", "$\\pm$").replace("–", "--")


def missing(latex: bool) -> str:
    return "--" if latex else "–"


def cell(value: float, spread: float, bold: bool, latex: bool, digits: str = ".3f") -> str:
    """A value, ``± spread`` where there is one, in bold where asked."""
    if pd.isna(value):
        return missing(latex)
    plus_minus = " $\\pm$ " if latex else " ± "
    text = f"{value:{digits}}" + ("" if pd.isna(spread) else f"{plus_minus}{spread:{digits}}")
    return (f"\\textbf{{{text}}}" if latex else f"**{text}**") if bold else text


def interval_text(value: float, low: float, high: float) -> str:
    """A value with its interval, ``0.0275 [0.0209, 0.0362]``, "–" where there is none."""
    return missing(False) if pd.isna(value) else f"{value:.3g} [{low:.3g}, {high:.3g}]"


def number(x: float, latex: bool) -> str:
    """A hyper-parameter as short as it goes (``5``, ``0.1``)."""
    return missing(latex) if pd.isna(x) else f"{x:g}"


def markdown_table(text: pd.DataFrame) -> str:
    """A frame of strings as a Markdown table."""
    lines = ["| " + " | ".join(text.columns) + " |", "|" + "---|" * len(text.columns)]
    lines += ["| " + " | ".join(row) + " |" for row in text.astype(str).itertuples(index=False)]
    return "\n".join(lines) + "\n"


def grouped_columns(text: pd.DataFrame) -> pd.DataFrame:
    """The frame with a two-row header where several columns share a label before their last
    ", " (``Latent KL (nats), paper``, ``..., run``, ``..., ratio``): the label once over its
    parts, so that a wide comparison fits the report's pane."""
    heads = [c.rsplit(", ", 1) if ", " in c else [c, ""] for c in text.columns]
    shared = pd.Series([h[0] for h in heads]).value_counts()
    pairs = [(h[0], h[1]) if shared[h[0]] > 1 else (", ".join(filter(None, h)), "") for h in heads]
    if all(part == "" for _, part in pairs):
        return text
    return text.set_axis(pd.MultiIndex.from_tuples(pairs), axis=1)


def html_table(text: pd.DataFrame, caption: str) -> str:
    """A frame of strings (bold as Markdown's ``**``) as a page of its own, which the report
    shows inline; columns that share a label under one header (grouped_columns)."""
    table = grouped_columns(text).to_html(index=False, border=0)
    body = re.sub(r"\*\*(.+?)\*\*", r"<b>\1</b>", table)
    return (
        f'<!DOCTYPE html>\n<html><head><meta charset="utf-8"><style>{HTML_STYLE}</style>'
        f"</head><body><p>{html.escape(caption)}</p>\n{body}\n</body></html>\n"
    )


def latex_table(text: pd.DataFrame, caption: str, **options: str) -> str:
    """A frame of LaTeX strings as a booktabs table (``\\usepackage{booktabs}``)."""
    return text.to_latex(index=False, escape=False, caption=caption, **options)


def table_texts(
    table: pd.DataFrame, text: pd.DataFrame, caption: str, latex: str | None = None
) -> dict[str, str]:
    """A table's files by suffix: every value of ``table`` as CSV; its strings ``text`` under
    ``caption`` in Markdown and as an HTML page; and, where given, its LaTeX."""
    texts = {
        ".csv": table.to_csv(index=False),
        ".md": f"{caption}\n\n{markdown_table(text)}",
        ".html": html_table(text, caption),
    }
    if latex is not None:
        texts[".tex"] = latex
    return texts


def write_table(
    stem: Path | str,
    table: pd.DataFrame,
    text: pd.DataFrame,
    caption: str,
    latex: str | None = None,
) -> None:
    """One table as ``stem``.csv, .md, .html and, where ``latex`` is given, .tex."""
    write_texts(stem, table_texts(table, text, caption, latex))


def write_texts(stem: Path | str, texts: dict[str, str]) -> None:
    """Each text as ``stem`` + its suffix, each written whole then renamed."""
    for suffix, text in texts.items():
        with replacing(f"{stem}{suffix}") as tmp:
            tmp.write_text(text)


def stamp_config(table: pd.DataFrame, runs: pd.DataFrame) -> str:
    """Put the config's name (the runs') first in ``table``, as every written table has it;
    return the name, for the caption."""
    name = str(runs["config"].iloc[0])
    table.insert(0, "config", name)
    return name
