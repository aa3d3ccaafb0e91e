"""Verdicts are computed from tables and tolerances, never typed; claims find their tables by
the parameters the tables recorded, never by position."""

from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml

from plectrum.presentation import analysis, scorecard
from plectrum.tables import write_table

ROOT = Path(__file__).resolve().parents[1]
CLAIMS = yaml.safe_load((ROOT / "config/paper_claims.yaml").read_text())["claims"]
REQUIRED = {"fig4_rms_S1", "fig4_rms_S3", "fig4_rms_S4", "fig6_rms_S1", "fig6_rms_S2",
            "fig6_rms_S3", "fig7a_period", "fig7b_period", "fig8_inverse_ratio",
            "fig3b_critical_speed", "fig3c_optimum_speed", "fig5c_impulse_monotone",
            "fig5_critical_overlap", "fig7a_cycles_repeat", "fig7b_first_largest",
            "fig7b_second_fails", "fig7b_rms_exceeds_7a", "fig8_one_then_four_fail",
            "fig2_mdtm_rk_agree"}


def test_claims_file_covers_the_required_claims():
    ids = [c["id"] for c in CLAIMS]
    assert len(ids) == len(set(ids))
    assert REQUIRED <= set(ids)
    scorecard.check_claims(CLAIMS)
    for c in CLAIMS:
        assert c["measure"]["name"] in scorecard.MEASURES, c["id"]
        for alt in c.get("explained_by", []):
            assert alt["kind"] in ("reading", "inconsistency"), c["id"]
            assert c.get("errata"), c["id"]  # an explanation is an erratum of the report


@pytest.fixture
def sweep_root(tmp_path):
    df = pd.DataFrame({"speed": [10.0, 20.0, 30.0], "w_d": 3.0,
                       "separation_time": [0.177, 0.15, 0.1],
                       "contact_end": ["loss", "geometric", "geometric"],
                       "impulse": [20.0, 39.0, 35.0]})
    write_table(df, tmp_path / "fig3/sweep.csv", extra={"axis": "speed"})
    return tmp_path


def _claim(tol):
    return {"id": "opt", "paper": 21.0, "measure": {"name": "optimum_speed",
                                                    "table": "fig3/sweep.csv"},
            "tolerance": {"rel": tol}, "errata": "E0"}


def test_changing_a_tolerance_changes_the_verdict(sweep_root):
    loose = scorecard.evaluate([_claim(0.1)], sweep_root).iloc[0]
    tight = scorecard.evaluate([_claim(0.01)], sweep_root).iloc[0]
    assert loose["verdict"] == "reproduced"
    assert tight["verdict"] == "not reproduced"
    assert tight["error"] == pytest.approx(1 / 21)
    assert tight["error_measure"] == "relative"
    assert "E0" in tight["reason"] and tight["measured"] == "20"


def test_zero_paper_value_uses_an_absolute_error(sweep_root):
    claim = {"id": "zero", "paper": 0.0, "statement": "agree",
             "measure": {"name": "critical_speed", "table": "fig3/sweep.csv"},
             "tolerance": {"abs": 0.5}}
    row = scorecard.evaluate([claim], sweep_root).iloc[0]
    assert row["error_measure"] == "absolute" and row["error"] == pytest.approx(10.0)
    assert np.isfinite(row["error"]) and row["paper"] == "0 (agree)"
    with pytest.raises(ValueError, match="absolute"):
        scorecard.evaluate([{**claim, "tolerance": {"rel": 0.1}}], sweep_root)


def test_statement_claims_and_explanations(sweep_root):
    claims = [
        {"id": "interior", "expect": True, "measure": {
            "name": "interior_maximum", "table": "fig3/sweep.csv", "column": "impulse",
            "by": "speed"}},
        {"id": "monotone", "expect": True, "measure": {
            "name": "monotone_nondecreasing", "table": "fig3/sweep.csv", "column": "impulse",
            "by": "speed"}, "errata": "E9"},
        {"id": "explained", "paper": 30.0, "tolerance": {"rel": 0.01},
         "measure": {"name": "optimum_speed", "table": "fig3/sweep.csv"},
         "explained_by": [{"kind": "reading", "text": "alternative reading",
                           "measure": {"name": "critical_speed", "table": "fig3/sweep.csv"}}],
         "errata": "E9"},
    ]
    out = scorecard.evaluate(claims, sweep_root).set_index("id")
    assert out.loc["interior", "verdict"] == "reproduced"
    assert out.loc["monotone", "verdict"] == "not reproduced"
    # optimum 20 != 30, and the alternative (critical speed 10) is not within 1 % either
    assert out.loc["explained", "verdict"] == "not reproduced"
    claims[2]["explained_by"][0]["measure"] = {"name": "summary", "table": {
        "in": "fig3/S*.parquet", "speed": 30.0}, "key": "k"}
    write_table(pd.DataFrame({"t": [0.0]}), sweep_root / "fig3/S1.parquet",
                extra={"summary": {"k": 30.1}, "speed": 30.0})
    out = scorecard.evaluate(claims, sweep_root).set_index("id")
    assert out.loc["explained", "verdict"] == "explained"
    assert out.loc["explained", "reason"].startswith("reading: alternative reading")


def _pluck_tables(root, speeds, w_d=3.0):
    for i, v in enumerate(speeds, start=1):
        t = np.linspace(0.0, 10.0, 11)
        write_table(pd.DataFrame({"t": t, "x": np.sin(t) * v}), root / f"fig3/S{i}.parquet",
                    params={"w_d": w_d, "omega": v / 300.0, "R": 300.0},
                    extra={"speed": v, "summary": {"rms_voltage": 0.0572}})


def test_an_edited_scenario_list_gives_no_verdict_on_a_mismatched_table(tmp_path):
    """fig3.speeds [10, 20, 28, 36, 50]: the claims at v_p = 15, 32, 40 find no table; none is
    judged on S1 (v_p = 10) or S3 (v_p = 28), even where S3's value would match 0.0572."""
    _pluck_tables(tmp_path, [10.0, 20.0, 28.0, 36.0, 50.0])
    fig4 = [c for c in CLAIMS if c["id"].startswith("fig4_")]
    out = scorecard.evaluate(fig4, tmp_path).set_index("id")
    for cid in ("fig4_rms_S1", "fig4_rms_S3", "fig4_rms_S4", "fig4_S3_largest"):
        assert out.loc[cid, "verdict"] == "not evaluated", cid
        assert out.loc[cid, "reason"].startswith("scenario not in this run"), cid
        assert out.loc[cid, "measured"] == "" and out.loc[cid, "tables"] == ""
    assert "speed = 32" in out.loc["fig4_rms_S3", "reason"]
    # the same tables in another order: the claim finds v_p = 32 wherever it is
    _pluck_tables(tmp_path, [32.0, 15.0, 40.0, 36.0, 50.0])
    out = scorecard.evaluate(fig4, tmp_path).set_index("id")
    assert out.loc["fig4_rms_S3", "verdict"] == "reproduced"
    assert out.loc["fig4_rms_S3", "tables"] == "fig3/S1.parquet"


def test_only_this_runs_tables_are_candidates(tmp_path):
    """A stale table left in results/ by an earlier run is not a scenario of this run."""
    _pluck_tables(tmp_path, [15.0, 32.0, 40.0])
    claim = [c for c in CLAIMS if c["id"] == "fig4_rms_S3"]
    out = scorecard.evaluate(claim, tmp_path, tables=["fig3/S1.parquet"]).iloc[0]
    assert out["verdict"] == "not evaluated"


def test_selectors_match_ranges_and_strings(tmp_path):
    write_table(pd.DataFrame({"pass": [1, 2, 3], "plucked": [True, False, True],
                              "impulse": [3.0, 0.0, 2.0], "zone_exit": [1.0, 2.0, 3.0]}),
                tmp_path / "periodic/b_passes.csv",
                params={"omega": 0.05}, extra={"zone": "rising", "revolutions": 3})
    t = scorecard.Tables(tmp_path)
    sel = {"in": "periodic/*_passes.csv", "omega": 0.05}
    assert t.select({**sel, "revolutions": {"min": 2}}) == "periodic/b_passes.csv"
    assert t.select({**sel, "zone": "rising"}) == "periodic/b_passes.csv"
    for bad in ({"revolutions": 5}, {"zone": "symmetric"}, {"revolutions": {"min": 4}}):
        with pytest.raises(scorecard.NotEvaluated):
            t.select({**sel, **bad})


def test_critical_and_optimum_points_have_one_definition():
    speed = pd.DataFrame({"speed": [5.0, 10.0, 15.0, 20.0, 30.0],
                          "separation_time": [0.18, 0.18, 0.18, 0.15, 0.1],
                          "contact_end": ["loss", "loss", "loss", "geometric", "geometric"],
                          "impulse": [10.0, 20.0, 30.0, 39.0, 35.0]})
    assert analysis.critical_point(speed, "speed").value == 15.0
    assert analysis.optimum_point(speed, "speed").value == 20.0
    overlap = speed.rename(columns={"speed": "w_d"}).iloc[::-1].reset_index(drop=True)
    overlap["w_d"] = [1.0, 2.0, 5.0, 6.0, 7.0]
    overlap["contact_end"] = ["geometric", "geometric", "loss", "loss", "loss"]
    assert analysis.critical_point(overlap, "w_d").value == 5.0
    assert analysis.critical_point(speed.assign(contact_end="geometric"), "speed") is None


def test_critical_point_is_the_exact_boundary_e6_computes():
    """The critical overlap of a sweep (the figure's marker and the scorecard's measure) is
    the boundary between its grid points, R sin(v_p tau_loss / R): the same number as
    errata E6 computes with the overlap out of the way (to the solvers' 1e-9), inside the
    bracket of the last geometric and the first loss-ended grid point; likewise the critical
    speed R asin(w_d / R) / tau_loss."""

    import plectrum
    from plectrum.presentation import analysis
    from plectrum.replication.errata import critical_overlap

    base = plectrum.baseline()
    sweep = plectrum.exact_sweep(base, [30.0], np.linspace(4.0, 7.0, 31))
    point = analysis.critical_point(sweep, "w_d", R=base.R)
    e6 = float(critical_overlap(base, [30.0], method="exact")["critical_overlap"].iloc[0])
    assert point.value == pytest.approx(e6, rel=1e-9)
    loss = sweep[sweep["contact_end"] == "loss"]["w_d"]
    geo = sweep[sweep["contact_end"] == "geometric"]["w_d"]
    assert geo.max() < point.value <= loss.min()
    assert analysis.critical_point(sweep, "w_d").value == loss.min()  # no R: the grid point
    speeds = plectrum.exact_sweep(base, np.linspace(10.0, 25.0, 31), [base.w_d])
    crit = analysis.critical_point(speeds, "speed", R=base.R)
    lost = speeds[speeds["contact_end"] == "loss"]["speed"]
    assert lost.max() <= crit.value < speeds[speeds["contact_end"] == "geometric"]["speed"].min()
