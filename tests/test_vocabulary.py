"""One vocabulary (issue 20): every public output's columns and keys are names of
plectrum.vocabulary, a sweep has the same header whatever the method, the per-pass table is
the same for all four methods, passes count from 1, and docs/architecture.md's vocabulary
table lists exactly the vocabulary."""

import io
import re
from contextlib import redirect_stdout
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

import plectrum
from plectrum import batch, cli, design
from plectrum.kernels import exact
from plectrum.simulate import SWEEP_COLUMNS, pluck_sweep
from plectrum.vocabulary import ALIASES, VOCABULARY

ROOT = Path(__file__).resolve().parents[1]
# a small case that plucks passes 1, 3, 5 and, at v_p = 30, releases geometrically
BASE = plectrum.baseline()


def _unknown(names):
    return sorted(set(names) - set(VOCABULARY) - set(ALIASES))


@pytest.fixture(scope="module")
def periodic_runs():
    return {m: plectrum.periodic_pluck(BASE, omega=0.05, revolutions=5, method=m,
                                       dt_sample=1.0) for m in ("rk", "taylor", "exact", "mdtm")}


def test_single_pluck_outputs_use_the_vocabulary():
    res = plectrum.single_pluck(BASE, 30.0, t_end=20.0, n_samples=11, method="exact")
    for name, cols in (("series", res.series.columns), ("episodes", res.episodes.columns),
                       ("events", res.trajectory.event_table.columns),
                       ("summary", res.summary())):
        assert _unknown(cols) == [], name
    assert res.contact_end == "geometric" and res.episodes["contact_end"].iloc[-1] == "geometric"
    assert res.trajectory.event_table["pass"].min() == 1


def test_periodic_pass_table_is_one_table_for_every_method(periodic_runs):
    ref = periodic_runs["rk"].passes
    assert _unknown(ref.columns) == []
    assert ref["pass"].tolist() == [1, 2, 3, 4, 5]
    for m, res in periodic_runs.items():
        assert list(res.passes.columns) == list(ref.columns), m
        assert res.plucked_passes == [1, 3, 5], m
        assert res.episodes["pass"].tolist() == [1, 3, 5], m
        assert list(res.passes["contact_end"]) == ["loss", "", "loss", "", "loss"], m
        assert _unknown(res.summary()) == [] and _unknown(res.episodes.columns) == [], m
        # the deprecated names still answer, with a warning, for one release
        with pytest.warns(DeprecationWarning):
            assert res.plucked_revolutions == res.plucked_passes
        s = res.summary()
        assert s["plucked_revolutions"] == s["plucked_passes"] and s["revolutions"] == 5


def test_sweep_has_one_header_for_every_method():
    kw = {"speeds": [10.0, 30.0], "t_end": 20.0}
    tables = {m: pluck_sweep(BASE, method=m, **kw) for m in ("rk", "taylor", "mdtm")}
    tables["exact kernel"] = exact.sweep(BASE, kw["speeds"], [BASE.w_d], t_end=20.0)
    for m, df in tables.items():
        assert list(df.columns) == list(SWEEP_COLUMNS), m
        assert df["contact_end"].tolist() == ["loss", "geometric"], m
        assert not df.isna().any().any(), m  # every column filled by every method
    assert _unknown(SWEEP_COLUMNS) == []
    # a geometric release: the max force is at the exit, the same from rk and the exact kernel
    np.testing.assert_allclose(tables["rk"]["max_contact_force"],
                               tables["exact kernel"]["max_contact_force"], rtol=1e-6)


def test_cli_sweep_writes_the_same_header_for_every_method():
    headers = {}
    for m in ("rk", "taylor", "exact"):
        buf = io.StringIO()
        with redirect_stdout(buf):
            assert cli.main(["sweep", "--speeds", "10,30", "--overlaps", "1,3", "--t-end", "20",
                             "--method", m, "--no-progress"]) == 0
        df = pd.read_csv(io.StringIO(buf.getvalue()))
        headers[m] = list(df.columns)
        assert df[["speed", "w_d"]].values.tolist() == [[10, 1], [10, 3], [30, 1], [30, 3]], m
    assert headers["rk"] == headers["taylor"] == headers["exact"] == list(SWEEP_COLUMNS)


def test_batch_and_map_outputs_use_the_vocabulary(periodic_runs):
    out = batch.periodic_batch(BASE, [0.05], BASE.w_d, revolutions=5)
    assert _unknown(out) == [] and _unknown(out["passes"]) == []
    ref = periodic_runs["exact"].passes
    for name in batch.PER_PASS:
        got = out["passes"][name][0]
        want = ref[name].to_numpy()
        if name == "contact_end":  # the kernel keeps the event kind; the table its name
            want = np.array([np.nan if k == "" else plectrum.kernels.contact.EVENT_NAMES.index(k)
                             for k in want])
        np.testing.assert_allclose(got.astype(float), want.astype(float), rtol=1e-12,
                                   err_msg=name)
    df = design.pluck_map(BASE, [0.05, 0.17], [3.0], revolutions=5)
    assert _unknown(df.columns) == [] and list(df.columns) == list(design.MAP_COLUMNS)
    assert _unknown(design.simulate_cells(BASE, {"omega": [0.05]}, 5)) == []


def test_architecture_lists_exactly_the_vocabulary():
    text = (ROOT / "docs/architecture.md").read_text()
    section = text.split("## Vocabulary", 1)[1].split("\n## ", 1)[0]
    names = re.findall(r"^\| `([a-z_0-9]+)` \|", section, flags=re.M)
    assert sorted(names) == sorted(VOCABULARY), (
        sorted(set(VOCABULARY) - set(names)), sorted(set(names) - set(VOCABULARY)))
