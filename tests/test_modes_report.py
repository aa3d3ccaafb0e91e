"""The modes section's statements and captions follow the tables (synthetic tables: a new
table gives new words and numbers, nothing is fixed text)."""

import pandas as pd

from plectrum.presentation import modes_report

CONV = pd.DataFrame({"modes": [1, 2, 3], "energy_uj": [300.0, 103.0, 100.0],
                     "max_clamp_strain": [1e-3, 1.2e-3, 1.1e-3],
                     "max_contact_force_n": [5.0, 3.0, 2.5],
                     "separation_time_ms": [0.2, 0.3, 0.3],
                     "mode1_release_share": [1.0, 0.6, 0.55]})
POINT = {"rpm": 600.0, "overlap_mm": 0.5, "window_ms": 8.0, "t_end": 200.0,
         "method": "taylor"}


def _maps(best_overlap_4):
    rows = []
    for n, ov_best in ((1, 0.1), (4, best_overlap_4)):
        for ov in (0.1, 0.3):
            rows.append({"modes": n, "rpm": 100.0, "overlap_mm": ov,
                         "mean_power_mw": 2.0 if ov == ov_best else 1.0, "feasible": True})
    return pd.DataFrame(rows)


def test_findings_follow_the_tables():
    text = " ".join(modes_report.findings(CONV, _maps(0.3), POINT, "Dev"))
    assert "300 µJ" in text and "100 µJ" in text and "3 times the energy" in text
    # N = 2 is +3 %: the energy is within 1 % only from N = 3 on
    assert "from N = 3 on" in text and "55 %" in text
    assert "The best design moves." in text
    assert "The best design stays." in " ".join(
        modes_report.findings(CONV, _maps(0.1), POINT, "Dev"))


def test_captions_state_the_tables_numbers():
    caps = modes_report.captions(CONV, _maps(0.3), POINT, [1, 2], "Dev")
    assert "N = 1, 2 beam modes (taylor)" in caps["modes_pluck"]
    assert "τ = 200" in caps["modes_pluck"] and "300 µJ with one mode" in caps["modes_pluck"]
    assert "N = 1 … 3 modes" in caps["modes_convergence"]
    assert "N = 4: 100 rpm, 0.3 mm (2 mW)" in caps["modes_map"]
    none = _maps(0.3).assign(feasible=False)
    assert "no feasible cell" in modes_report.captions(CONV, none, POINT, [1], "Dev")["modes_map"]
