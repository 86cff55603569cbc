"""Rule `report_landing`: the report's landing page, the description with the study's findings."""

from datetime import date
from pathlib import Path

import pandas as pd

from armvae.files import replacing
from armvae.records.archive import commit_of
from armvae.report.landing import landing
from armvae.workflow import logged

with logged(snakemake.log[0]):
    params = snakemake.params
    findings = {
        variant: pd.read_csv(claims)
        for variant, claims in zip(params.variants, snakemake.input.claims, strict=True)
    }
    text = landing(
        Path(snakemake.input.description).read_text(),
        findings,
        params.config_name,
        commit_of(Path(snakemake.input.description).parent),
        date.today().isoformat(),
        params.category,
    )
    with replacing(snakemake.output.page) as tmp:
        Path(tmp).write_text(text)
    print(f"{snakemake.output.page}: findings of {', '.join(findings)}")
