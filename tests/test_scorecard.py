"""Verdicts are computed from tables and tolerances, never typed."""

import pandas as pd
import pytest
import yaml
from test_workflow import ROOT

from plectrum import scorecard
from plectrum.tables import write_table

REQUIRED = {"fig4_rms_S1", "fig4_rms_S3", "fig4_rms_S4", "fig6_rms_S1", "fig6_rms_S2",
            "fig6_rms_S3", "fig7a_period", "fig7b_period", "fig8_inverse_ratio",
            "fig3b_critical_speed", "fig3c_optimum_speed", "fig5c_impulse_monotone",
            "fig5_critical_overlap", "fig7a_cycles_repeat", "fig7b_first_largest",
            "fig7b_second_fails", "fig7b_rms_exceeds_7a", "fig8_one_then_four_fail",
            "fig2_mdtm_rk_agree"}


def test_claims_file_covers_the_required_claims():
    claims = yaml.safe_load((ROOT / "config/paper_claims.yaml").read_text())["claims"]
    ids = [c["id"] for c in claims]
    assert len(ids) == len(set(ids))
    assert REQUIRED <= set(ids)
    for c in claims:
        assert c["measure"]["name"] in scorecard.MEASURES, c["id"]


@pytest.fixture
def sweep_root(tmp_path):
    df = pd.DataFrame({"speed": [10.0, 20.0, 30.0], "w_d": 3.0,
                       "separation_time": [0.177, 0.15, 0.1],
                       "contact_end": ["loss", "geometric", "geometric"],
                       "impulse": [20.0, 39.0, 35.0]})
    write_table(df, tmp_path / "fig3/sweep.csv")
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
    assert tight["relative_error"] == pytest.approx(1 / 21)
    assert "E0" in tight["reason"] and "measured 20" in tight["reason"]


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
         "explained_by": {"name": "critical_speed", "table": "fig3/sweep.csv"},
         "explanation": "alternative reading"},
    ]
    out = scorecard.evaluate(claims, sweep_root).set_index("id")
    assert out.loc["interior", "verdict"] == "reproduced"
    assert out.loc["monotone", "verdict"] == "not reproduced"
    # optimum 20 != 30, and the alternative (critical speed 10) is not within 1 % either
    assert out.loc["explained", "verdict"] == "not reproduced"
    claims[2]["explained_by"] = {"name": "summary", "table": "fig3/S1.parquet", "key": "k"}
    write_table(pd.DataFrame({"t": [0.0]}), sweep_root / "fig3/S1.parquet",
                extra={"summary": {"k": 30.1}})
    out = scorecard.evaluate(claims, sweep_root).set_index("id")
    assert out.loc["explained", "verdict"] == "explained"
