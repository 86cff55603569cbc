"""The report as a reader sees it: its pages opened in a real browser (Debian's chromium,
headless), measured by a script put into each page."""

import html
import json
import os
import re
import shutil
import subprocess
from pathlib import Path

import pytest

# The first view a reader gets: a laptop's window, the report opened in Debian's chromium
WINDOW = (1366, 900)
# Run in the page once the report's scripts have drawn it: where the landing text lies in the
# window, written into the page for --dump-dom to carry out
FIRST_VIEW = """<script>
window.addEventListener("load", () => setTimeout(() => {
  const holding = (...texts) => [...document.body.querySelectorAll("*")]
    .filter((e) => e.getBoundingClientRect().height > 0)  // shown, not the page's data
    .filter((e) => texts.every((t) => e.textContent.includes(t)))
    .sort((a, b) => a.textContent.length - b.textContent.length)[0];
  const box = (e) => { const r = e.getBoundingClientRect(); return [r.top, r.bottom]; };
  try {
  const title = holding("Disentangling VAEs on robot-arm trajectories");
  const landing = holding("Disentangling VAEs", "Where to look");
  document.body.dataset.measured = JSON.stringify({
    height: window.innerHeight, title: box(title), found: box(holding("Found: of the paper")),
    landing: box(landing), scrolled: document.scrollingElement.scrollTop,
  });
  } catch (error) { document.body.dataset.measured = JSON.stringify({error: String(error)}); }
}, 3000));
</script>"""


def measured(page: Path, script: str, window: tuple[int, int], tmp_path: Path) -> dict:
    """What ``script`` (run in ``page`` once it has loaded, in a headless chromium window of
    ``window``'s size) writes as JSON into the body's ``data-measured``."""
    browser = shutil.which("chromium")
    if browser is None:
        message = "Debian's chromium renders the report: `make test` installs it as root"
        if os.environ.get("CI"):
            pytest.fail(message)
        pytest.skip(message)
    copy = tmp_path / f"measured_{page.name}"
    head, tail = page.read_text().rsplit("</body>", 1)  # the page's own, its last
    copy.write_text(head + script + "</body>" + tail)
    size = f"--window-size={window[0]},{window[1]}"
    flags = ["--headless", "--no-sandbox", "--disable-gpu", size, "--virtual-time-budget=20000"]
    done = subprocess.run(
        [browser, *flags, "--dump-dom", copy.as_uri()], capture_output=True, text=True, timeout=120
    )
    found = re.search(r'data-measured="([^"]+)"', done.stdout)
    assert found, f"{page} did not measure itself: {done.stderr[-2000:]}"
    return json.loads(html.unescape(found[1]))


@pytest.mark.workflow
@pytest.mark.slow
def test_the_report_opens_on_its_title_and_findings(smoke_report, tmp_path):
    """snakemake --report centres a tall landing text and cuts off its top: the smoke study's
    landing page fits the first view, its title and findings inside it and nothing above."""
    view = measured(smoke_report, FIRST_VIEW, WINDOW, tmp_path)
    assert view["scrolled"] == 0
    assert view["landing"][0] >= 0 and view["landing"][1] <= view["height"], view
    assert 0 <= view["title"][0] < view["found"][1] <= view["height"], view


PANE = 996  # pixels: the report's pane beside its menu, in a window of WINDOW's width
WIDE = ("budget_",)  # a table wide by design, a column per budget, which scrolls
WIDTH = """<script>
window.addEventListener("load", () => setTimeout(() => {
  document.body.dataset.measured = JSON.stringify({width: document.scrollingElement.scrollWidth});
}, 1000));
</script>"""


@pytest.mark.workflow
@pytest.mark.slow
def test_every_table_of_the_report_fits_its_pane(smoke_run, tmp_path):
    """A table wider than the pane hides its last columns: the paper side by side was 1,130 px.
    The budget table is wide by design and scrolls; the table of all runs scrolls inside its
    own frame."""
    pages = [
        p for p in sorted((smoke_run / "tables").glob("*.html")) if not p.name.startswith(WIDE)
    ]
    assert any(p.name.startswith("paper_") for p in pages)
    widths = {p.name: measured(p, WIDTH, (PANE, 700), tmp_path)["width"] for p in pages}
    assert all(w <= PANE for w in widths.values()), widths
