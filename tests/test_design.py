"""plectrum.design: map cells against periodic_pluck, chunking, patterns, Sobol, best design.

Small grids and few passes only: the default maps are the workflow's job.
"""

import numpy as np
import pytest

import plectrum
from plectrum import design
from plectrum.kernels.model import I_WORK
from plectrum.tables import read_table, write_table

BASE = plectrum.baseline()


# --- the map against periodic_pluck (Figs. 7b and 8) ----------------------------------------


@pytest.mark.parametrize("method", ["rk", "taylor"])
def test_map_cells_equal_periodic_pluck(method):
    df = design.pluck_map(BASE, [0.05, 0.17], [3.0], revolutions=5, method=method)
    assert list(df.columns[:5]) == ["omega", "w_d", "zone", "revolutions", "plucked_passes"]
    for _, row in df.iterrows():
        res = plectrum.periodic_pluck(BASE, omega=row["omega"], revolutions=5, method=method,
                                      dt_sample=design.DEFAULT_DT_SAMPLE)
        passes = [int(p) for p in row["plucked_passes"].split(",")]
        assert passes == res.plucked_passes
        assert row["harvested_energy"] == res.harvested_energy
        assert row["max_contact_force"] == res.passes["max_contact_force"].max()
        assert row["t_end"] == res.stats["t_end"]
        assert row["mean_power"] == res.harvested_energy / res.stats["t_end"]
        work = res.passes["plectrum_work"].sum()
        assert row["efficiency"] == pytest.approx(res.harvested_energy / work, rel=1e-12)
        assert row["beam_work"] == res.trajectory.final_state[I_WORK]
        assert row["max_displacement"] >= np.abs(res.series["x"]).max()
    # the paper's claims the cells reproduce: Fig. 7b misses passes 2 and 4, Fig. 8 plucks once
    assert df["plucked_passes"].tolist() == ["1,3,5", "1"]
    assert df["pluck_fraction"].tolist() == [0.6, 0.2]


def test_simulate_cells_contract():
    sim = design.simulate_cells(BASE, {"omega": [0.05, 0.17], "w_d": 3.0}, revolutions=4)
    for k in design.PASS_KEYS:
        assert sim[k].shape == (2, 4)
    for k in design.CELL_KEYS:
        assert sim[k].shape == (2,)
    assert sim["plucked"].dtype == bool
    np.testing.assert_allclose(sim["pass_harvested_energy"].sum(axis=1),
                               sim["harvested_energy"], rtol=1e-12)
    assert np.all(sim["max_contact_force"][~sim["plucked"]] == 0.0)
    # omega = 0.17 releases geometrically: the drive did more work than reached the beam
    assert sim["plectrum_work"][1] > 2 * sim["beam_work"][1]
    assert sim["plectrum_work"][0] == pytest.approx(sim["beam_work"][0], rel=1e-12)
    with pytest.raises(plectrum.ParameterError):
        design.simulate_cells(BASE, {"omega": [0.05, 0.1], "w_d": [1.0, 2.0, 3.0]})
    with pytest.raises(plectrum.ParameterError):
        design.simulate_cells(BASE, {"speed": [1.0]})


def test_max_displacement_sampling_accuracy():
    cells = {"omega": [0.05, 0.17, 0.3], "w_d": [3.0, 3.0, 7.5]}
    fine = design.simulate_cells(BASE, cells, 4, dt_sample=0.01)["max_displacement"]
    used = design.simulate_cells(BASE, cells, 4)["max_displacement"]
    np.testing.assert_allclose(used, fine, rtol=1e-5)


def test_grid_order_and_chunks_cover_rows():
    om, wd = design.grid_cells([1.0, 2.0], [3.0, 4.0, 5.0])
    assert om.tolist() == [1, 1, 1, 2, 2, 2] and wd.tolist() == [3, 4, 5, 3, 4, 5]
    for n in (1, 2, 4, 7):
        idx = np.concatenate([np.arange(10)[design.chunk_slice(10, c, n)] for c in range(n)])
        assert idx.tolist() == list(range(10))
    with pytest.raises(plectrum.ParameterError):
        design.chunk_slice(10, 3, 3)


def test_chunked_map_is_byte_identical(tmp_path):
    omega, w_d = [0.05, 0.1, 0.17], [1.0, 3.0]

    def gathered(n_chunks):
        parts = []
        for c in range(n_chunks):
            df = design.pluck_map(BASE, omega, w_d, revolutions=3, chunk=c, n_chunks=n_chunks)
            path = write_table(df, tmp_path / f"{n_chunks}_{c}.parquet", params=BASE,
                               method="taylor",
                               extra={"zone": "rising", "chunk": c, "n_chunks": n_chunks})
            parts.append(read_table(path))
        out = tmp_path / f"gathered_{n_chunks}.parquet"
        design.write_gathered([df for df, _ in parts], parts[0][1], out)
        return out.read_bytes()

    one = gathered(1)
    assert gathered(2) == one
    assert gathered(4) == one


# --- patterns ----------------------------------------------------------------------------------


@pytest.mark.parametrize("seq,expected", [
    ([1] * 30, "every"),
    ([1, 0] * 15, "every 2nd"),
    ([1] * 10 + [1, 0, 0] * 6 + [1, 0], "every 3rd"),
    ([1, 0, 0, 0, 0] * 6, "every 5th"),
    ([1] + [0] * 29, "none"),
    ([1, 1, 0, 0, 0] * 6, "2 in 5"),
    ([1] * 10 + [1, 0, 1, 1, 0, 0, 0, 1, 0, 1, 1, 1, 0, 0, 1, 0, 0, 0, 0, 1], "irregular"),
    ([0] * 10 + [1] * 20, "every"),  # the first 10 passes are the transient
    ([1, 0, 1, 0, 1], "every 2nd"),  # short runs: at most a third of the passes are skipped
])
def test_classify_pattern(seq, expected):
    assert design.classify_pattern(np.array(seq, dtype=bool)) == expected


def test_ordinals():
    assert [design.ordinal(k) for k in (2, 3, 4, 11, 12, 13, 21, 22, 23, 101)] == [
        "2nd", "3rd", "4th", "11th", "12th", "13th", "21st", "22nd", "23rd", "101st"]
    assert design.pattern_period([]) == 0
    assert design.pattern_period([1, 0, 1, 1]) == -1


def test_axis_values():
    assert design.axis_values({"min": 1, "max": 3, "n": 3}).tolist() == [1, 2, 3]
    np.testing.assert_allclose(design.axis_values({"min": 1, "max": 100, "n": 3, "log": True}),
                               [1, 10, 100])
    assert design.axis_values([0.5, 2]).tolist() == [0.5, 2.0]


# --- sensitivity -------------------------------------------------------------------------------


def test_sobol_dummy_input_is_not_sensitive():
    ranges = {"w_d": [1.0, 5.0], "v_p": [15.0, 60.0], "rho": [1.0, 20.0]}
    indices, samples = design.sobol_indices(BASE, ranges, n_base=32, revolutions=2, seed=3,
                                            num_resamples=50)
    assert len(samples) == 32 * (len(ranges) + 1 + 2)
    st = indices.set_index(["output", "input"])["ST"]
    for q in design.SENSITIVITY_OUTPUTS:
        assert st[(q, design.DUMMY)] < 0.02
        assert max(st[(q, k)] for k in ranges) > 0.1  # the real inputs do matter
    assert {"S1", "S1_conf", "ST", "ST_conf"} <= set(indices.columns)


# --- best design -------------------------------------------------------------------------------


def test_best_design_satisfies_limits_and_beats_its_grid():
    bounds = {"omega": [0.03, 0.12], "w_d": [1.0, 5.0], "rho": [1.0, 10.0]}
    limits = {"max_contact_force": 500.0, "max_displacement": 30.0}
    kw = {"revolutions": 3, "seed": 2, "popsize": 3, "maxiter": 3, "polish_step": 0.02,
          "polish_iter": 150, "polish_min_step": 5e-3}
    res = design.best_design(BASE, bounds, limits, **kw)
    opt = res["optimum"]
    assert opt["feasible"] and opt["pluck_fraction"] == 1.0
    assert opt["max_contact_force"] <= limits["max_contact_force"]
    assert opt["max_displacement"] <= limits["max_displacement"]
    for k, (lo, hi) in bounds.items():
        assert lo <= opt[k] <= hi
    assert opt["mean_power"] >= res["de"]["mean_power"]  # the polish never loses
    grid = design.grid_check(BASE, opt, bounds, limits, revolutions=3, rel_width=0.02, n=3)
    assert len(grid) == 27 and grid["feasible"].any()
    assert not grid["better"].any()
    short = {**kw, "maxiter": 1, "polish_iter": 3}
    a, b = (design.best_design(BASE, bounds, limits, **short) for _ in range(2))
    assert a["optimum"]["mean_power"] == b["optimum"]["mean_power"]  # seeded: deterministic
    assert a["nfev"] == b["nfev"]


def test_point_table_equals_map_cells():
    pts = design.point_table(BASE, [[0.05, 3.0], [0.17, 1.0]], revolutions=3,
                             zones=("rising", "symmetric"))
    assert pts["zone"].tolist() == ["rising", "rising", "symmetric", "symmetric"]
    grid = design.pluck_map(BASE, [0.05], [3.0], revolutions=3, zone="symmetric")
    row = pts[(pts["zone"] == "symmetric") & (pts["omega"] == 0.05)].reset_index(drop=True)
    assert row[list(grid.columns)].equals(grid)
