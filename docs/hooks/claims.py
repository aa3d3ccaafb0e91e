"""mkdocs hook: the tables a page shows that are generated from the repository's files, so
the site cannot drift from them. ``{{ claims_table }}`` in a page becomes the claims of
config/paper_claims.yaml (id, where, claim, the paper's value, the tolerance)."""

from __future__ import annotations

from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[2]


def _tolerance(tol: dict) -> str:
    parts = []
    for key, value in (tol or {}).items():
        parts.append({"rel": f"{value:.0%} relative", "abs": f"± {value:g}"}.get(
            key, f"{key} {value}"))
    return ", ".join(parts) or "exact"


def claims_table() -> str:
    claims = yaml.safe_load((ROOT / "config/paper_claims.yaml").read_text())["claims"]
    rows = ["| id | where | claim | paper | tolerance |", "|---|---|---|---|---|"]
    for c in claims:
        paper = c.get("paper", "")
        rows.append(f"| `{c['id']}` | {c.get('where', '')} | {c.get('claim', '')} | {paper} | "
                    f"{_tolerance(c.get('tolerance'))} |")
    return "\n".join(rows)


def on_page_markdown(markdown: str, page, config, files) -> str:
    if "{{ claims_table }}" in markdown:
        markdown = markdown.replace("{{ claims_table }}", claims_table())
    return markdown
