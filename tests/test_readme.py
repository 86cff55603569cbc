"""The README as a newcomer reads it: every Python block runs as written, from a checkout's root
after a study."""

import re
import subprocess
import sys

import pytest
from helpers import ROOT

README = ROOT / "README.md"
PYTHON_BLOCK = re.compile(r"^```python\n(.*?)^```$", re.MULTILINE | re.DOTALL)


def python_blocks(markdown: str) -> list[str]:
    """The ```python blocks of a Markdown text, in order: what a user types (shell blocks are
    indented, and not run)."""
    return PYTHON_BLOCK.findall(markdown)


def test_every_python_block_of_the_readme_is_found():
    text = README.read_text()
    assert len(python_blocks(text)) == text.count("```python") > 0


@pytest.mark.slow
def test_every_python_block_of_the_readme_runs_as_written(checkout_2d):
    # one session, block after block, in a checkout whose results/ hold the runs the blocks name
    script = "\n".join(python_blocks(README.read_text()))
    done = subprocess.run(
        [sys.executable, "-c", script], cwd=checkout_2d, capture_output=True, text=True
    )
    assert done.returncode == 0, done.stderr[-3000:]
