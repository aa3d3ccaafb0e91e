"""Shared test helpers and fixtures (tests import no other test module)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[1]


def nonfinite_cells(results_dir, allow=()) -> list[tuple[str, str, int]]:
    """Every (file, column, count) of NaN or +-inf cells in the CSV and Parquet tables under
    ``results_dir`` (recursively). ``allow``: (file-name glob, column) pairs where NaN is a
    documented "not applicable" (e.g. the contact time of a pass that did not pluck).

    The workflow test calls it (as the fixture of the same name) on its run directory.
    """
    from plectrum.tables import read_table

    bad = []
    for path in sorted(Path(results_dir).rglob("*")):
        if path.suffix not in (".csv", ".parquet"):
            continue
        df, _ = read_table(path)
        numeric = df.select_dtypes(include=[np.number])
        for col in numeric.columns:
            if any(path.match(glob) and col == c for glob, c in allow):
                continue
            n = int((~np.isfinite(numeric[col].to_numpy(dtype=float))).sum())
            if n:
                bad.append((str(path.relative_to(results_dir)), col, n))
    return bad


@pytest.fixture(name="nonfinite_cells")
def _nonfinite_cells_fixture():
    return nonfinite_cells


@pytest.fixture
def root():
    """The repository's root directory."""
    return ROOT
