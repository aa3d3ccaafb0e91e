"""The documentation site's sources (mkdocs.yml; `make docs` builds them strictly, and
`make test` runs it): the tutorials are kept without outputs (they execute when the site is
built), every page is in the nav, and the README stays a short landing page."""

from __future__ import annotations

import json
import re
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[1]


def _nav_files(nav):
    for item in nav:
        value = next(iter(item.values())) if isinstance(item, dict) else item
        if isinstance(value, list):
            yield from _nav_files(value)
        else:
            yield value


def test_tutorials_are_stored_without_outputs():
    notebooks = sorted((ROOT / "docs/tutorials").glob("*.ipynb"))
    assert len(notebooks) == 2
    for nb in notebooks:
        cells = json.loads(nb.read_text())["cells"]
        code = [c for c in cells if c["cell_type"] == "code"]
        assert code, nb.name
        for c in code:
            assert c["outputs"] == [] and c["execution_count"] is None, nb.name
            assert "id" in c


def test_every_page_is_in_the_nav_and_exists():
    config = yaml.load((ROOT / "mkdocs.yml").read_text(), Loader=yaml.BaseLoader)
    nav = set(_nav_files(config["nav"]))
    pages = {p.relative_to(ROOT / "docs").as_posix() for p in (ROOT / "docs").rglob("*")
             if p.suffix in (".md", ".ipynb")}
    assert nav == pages
    assert config["strict"] == "true"


def test_readme_is_a_short_landing_page():
    """<= 10 KB, the quick start's two commands in its first screen (50 lines), the overview
    figure committed, links that resolve, and no development history."""
    text = (ROOT / "README.md").read_text()
    assert len(text.encode()) <= 10 * 1024
    first = "\n".join(text.splitlines()[:50])
    assert "make replicate" in first and "make test" in first
    for target in re.findall(r"\]\(([^)#]+)\)", text):
        if not target.startswith("http"):
            assert (ROOT / target).exists(), target
    assert "docs/img/overview.png" in text
    for word in ("Issue ", "issue ", "this run", "was "):
        assert word not in text, word
