"""Bad and edge inputs at the newer entry points, in one process: device files
(`load_device`), the design of a device (`device_model`, `si_design_map`) and
`periodic_cells`. Each case is refused with a ParameterError that names the field as the
user gave it, or gives a finite result that obeys the energy bound of a run from rest
(harvested energy <= the work done on the beam, both >= 0 to round-off)."""

import math

import numpy as np
import pytest
import yaml

import plectrum
from plectrum import ParameterError
from plectrum.design import devices
from plectrum.physical import FIELD_RANGES, HARVESTER_DIR, HarvesterFileError

GOOD = (HARVESTER_DIR / "pzt5h_bimorph.yaml").read_text()
DATA = yaml.safe_load(GOOD)
# where each numeric key sits in the device file
KEYS = [(("substrate",), k) for k in DATA["substrate"]] + \
       [(("piezo",), k) for k in DATA["piezo"]] + \
       [(("rotor",), k) for k in ("radius_mm", "kappa")] + \
       [(("limits",), k) for k in DATA["limits"]] + [((), "load_kohm"), ((), "damping_ratio")]
BAD_VALUES = [-1.0, 0.0, 1e300, float("nan"), float("inf"), "abc", True, [], {}, 1e-300]


def _write(tmp_path, name, data):
    path = tmp_path / f"{name}.yaml"
    path.write_text(data if isinstance(data, str) else yaml.safe_dump(data))
    return path


def _device_cases():
    for where, key in KEYS:
        for value in BAD_VALUES:
            data = yaml.safe_load(GOOD)
            node = data
            for part in where:
                node = node[part]
            node[key] = value
            yield f"{'.'.join((*where, key))}={value!r}", data, key
    structural = {
        "scalar": "pzt5h\n", "number": "1\n", "empty": "", "blank": "\n\n# only a comment\n",
        "list": "- name\n- layers\n", "duplicate": GOOD + "damping_ratio: 0.02\n",
        "nested duplicate": GOOD.replace("  kappa: 200.0", "  kappa: 200.0\n  kappa: 300.0"),
        "limits list": GOOD.split("limits:")[0] + "limits: []\n",
        "limits zero": GOOD.split("limits:")[0] + "limits: 0\n",
        "limits text": GOOD.split("limits:")[0] + "limits: none\n",
        "rotor list": GOOD.replace("rotor:\n", "rotor: []\nold_rotor:\n"),
        "rpm scalar": GOOD.replace("rpm: [60.0, 1200.0]", "rpm: 60"),
        "rpm reversed": GOOD.replace("rpm: [60.0, 1200.0]", "rpm: [1200.0, 60.0]"),
        "plectra text": GOOD.replace("plectra: 4", "plectra: four"),
        "plectra float": GOOD.replace("plectra: 4", "plectra: 4.5"),
        "layers 3": GOOD.replace("layers: 2", "layers: 3"),
        "name list": GOOD.replace('name: "PZT-5H bimorph"', "name: [a, b]"),
        "unknown key": GOOD + "colour: red\n",
        "not yaml": "name: [unclosed\n",
        "exponent text": GOOD.replace("kappa: 200.0", "kappa: 2.0e2"),
    }
    for name, text in structural.items():
        yield name, text, None


DEVICE_CASES = list(_device_cases())


def test_device_files_are_refused_by_their_key_or_load(tmp_path):
    accepted = 0
    for i, (name, data, key) in enumerate(DEVICE_CASES):
        path = _write(tmp_path, f"case{i}", data)
        try:
            device = devices.load_device(path)
        except HarvesterFileError as exc:
            text = str(exc)
            assert path.name in text, (name, text)           # the file, as the user gave it
            if key is not None:
                assert key in text, (name, text)               # the key
            assert "Traceback" not in text and "Errno" not in text
            continue
        accepted += 1
        # what loads is in its physical range and gives a valid model, or a named refusal
        try:
            p, _ = devices.device_model(device, 300.0, 0.2)
        except devices.DesignInputError as exc:
            assert exc.name in devices.DESIGN_INPUTS.values(), (name, exc)
            continue
        assert all(math.isfinite(v) for v in p.as_dict().values()), name
    # the shipped file's own values and the in-range edits load; the rest are refused
    assert 0 < accepted < len(DEVICE_CASES) // 2


def test_every_numeric_key_has_a_physical_range():
    for _where, key in KEYS:
        assert key in FIELD_RANGES or key == "damping_ratio", key


@pytest.fixture(scope="module")
def device():
    return devices.load_device(HARVESTER_DIR / "pzt5h_bimorph.yaml")


DESIGN_REFUSALS = [
    ({"rpm": [0.001]}, "rpm"), ({"rpm": [1e-6, 100.0]}, "rpm"),
    ({"overlap_mm": [50.0]}, "overlap_mm"), ({"overlap_mm": [19.0]}, "plectra"),
    ({"load_kohm": 1e-5}, "load_kohm"), ({"load_kohm": 1e-12}, "load_kohm"),
    ({"revolutions": 1_000_000}, "revolutions"), ({"revolutions": 0}, "revolutions"),
    ({"revolutions": "abc"}, "revolutions"), ({"revolutions": 2.5}, "revolutions"),
    ({"plectra": 0}, "plectra"), ({"plectra": 1000}, "plectra"),
    ({"plectra": 20, "overlap_mm": [5.0]}, "plectra"),
]


@pytest.mark.parametrize(("change", "field"), DESIGN_REFUSALS)
def test_design_refusals_name_the_input(device, change, field):
    kw = {"rpm": [300.0], "overlap_mm": [0.2], "revolutions": 2, **change}
    with pytest.raises(devices.DesignInputError) as info:
        devices.si_design_map(device, **kw)
    assert info.value.name == field, str(info.value)
    assert str(info.value).startswith(f"invalid {field}=")


def _energy_bound(harvested, work):
    """A run from rest: 0 <= harvested <= work on the beam, to round-off of the work."""
    tiny = 1e-9 * np.maximum(1.0, np.abs(work))
    assert np.all(np.isfinite(harvested)) and np.all(np.isfinite(work))
    assert np.all(harvested >= -tiny) and np.all(harvested <= work + tiny)


def test_design_edges_give_finite_bounded_maps(device):
    for kw in ({"rpm": [60.0, 1200.0], "overlap_mm": [1e-6, 0.5]},
               {"rpm": [100.0], "overlap_mm": [0.2], "load_kohm": 1e6},
               {"rpm": [100.0], "overlap_mm": [0.2], "plectra": 1}):
        df = devices.si_design_map(device, revolutions=2, **kw)
        assert np.all(np.isfinite(df["mean_power_mw"]))
        _energy_bound(df["harvested_energy"].to_numpy(), df["beam_work"].to_numpy())


def _cell_cases():
    rng = np.random.default_rng(20261222)
    n = 4
    good = {"omega": np.linspace(0.05, 0.2, n)}
    yield {"omega": np.ones((2, 2))}, 3, "omega", None
    yield {"omega": [0.1, 0.2], "w_d": [1.0, 2.0, 3.0]}, 3, "w_d", None
    yield {"omega": "abc"}, 3, "omega", None
    yield {"omega": [0.1, "x"]}, 3, "omega", None
    yield {"omega": []}, 3, "omega", None
    yield {"omega": True}, 3, "omega", None
    yield {"omegaa": [0.1]}, 3, "omegaa", None
    yield [0.1, 0.2], 3, "cells", None
    yield "omega", 3, "cells", None
    for rev in ("abc", 0, -1, 2.5, 100_000_000, float("nan"), None, True):
        yield good, rev, "revolutions", None
    fields = {"eta": (-1.0, 1e300), "kappa": (-1.0, 1e300), "rho": (0.0, 1e16),
              "theta_e": (0.0, 1e300), "R": (0.0, (1e300, "w_d")), "omega": (0.0, 1e-9),
              "w_d": (0.0, 301.0), "gamma": (1e300, float("inf")), "phi0": (1e300, np.nan),
              "n_plectra": (0.0, 2.5)}
    for name, values in fields.items():
        for bad in values:
            bad, named = bad if isinstance(bad, tuple) else (bad, name)
            cells = dict(good)
            column = np.full(n, getattr(plectrum.baseline(), name), dtype=float)
            i = int(rng.integers(n))
            column[i] = bad
            cells[name] = column
            yield cells, 3, named, i


CELL_CASES = list(_cell_cases())


def test_periodic_cells_refuses_by_field_and_cell():
    base = plectrum.baseline()
    for cells, revolutions, field, cell in CELL_CASES:
        with pytest.raises(ParameterError) as info:
            plectrum.periodic_cells(base, cells, revolutions=revolutions)
        assert info.value.name == field, (field, str(info.value))
        assert info.value.cell == cell, (field, str(info.value))  # the cell at fault


def test_periodic_cells_edges_are_finite_and_bounded():
    base = plectrum.baseline()
    cells = {"omega": [1e-3, 0.05, 0.17, 2.0], "w_d": [1e-6, 3.0, 299.0, 3.0],
             "rho": [1e-3, 4.78, 100.0, 4.78]}
    for method in ("auto", "taylor"):
        out = plectrum.periodic_cells(base, cells, revolutions=3, method=method)
        assert out["ok"].all()
        _energy_bound(out["harvested_energy"], out["beam_work"])


def test_the_fuzz_covers_200_cases():
    assert len(DEVICE_CASES) + len(DESIGN_REFUSALS) + len(CELL_CASES) >= 200
