"""Every invalid workflow config is refused before any job, naming the field (issue 15).

Mutations are generated from the current config/config.yaml (seeded, deterministic) and run
in one process through validate_config of workflow/config_check.py, the function the
workflow's common.smk calls; a few real ``snakemake -n`` runs show the same refusal from the command
line, before any job and without a traceback.
"""

import copy
import math
import random
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "workflow"))
from config_check import ConfigError, validate_config  # noqa: E402 - the workflow's own module

SCHEMA = yaml.safe_load((ROOT / "workflow/schemas/config.schema.yaml").read_text())
CONFIG = yaml.safe_load((ROOT / "config/config.yaml").read_text())
SEED = 20230613


def _leaves(node, path=()):
    if isinstance(node, dict):
        for k, v in node.items():
            yield from _leaves(v, (*path, k))
    elif isinstance(node, list):
        for i, v in enumerate(node):
            yield from _leaves(v, (*path, i))
    else:
        yield path, node


def _objects(node, path=()):
    if isinstance(node, dict):
        yield path, node
        for k, v in node.items():
            yield from _objects(v, (*path, k))
    elif isinstance(node, list):
        for i, v in enumerate(node):
            yield from _objects(v, (*path, i))


def _name(path) -> str:
    out = ""
    for p in path:
        out += f"[{p}]" if isinstance(p, int) else (f".{p}" if out else str(p))
    return out


def _set(config, path, value):
    node = config
    for p in path[:-1]:
        node = node[p]
    node[path[-1]] = value


def _delete(config, path):
    node = config
    for p in path[:-1]:
        node = node[p]
    del node[path[-1]]


def _resolve(schema):
    while "$ref" in schema:
        node = SCHEMA
        for part in schema["$ref"].lstrip("#/").split("/"):
            node = node[part]
        schema = node
    return schema


def _leaf_schema(path):
    """The schema node of a config path (None where the schema is open-ended)."""
    node = _resolve(SCHEMA)
    for p in path:
        if isinstance(p, int):
            if "prefixItems" in node and p < len(node["prefixItems"]):
                node = _resolve(node["prefixItems"][p])
            else:
                node = _resolve(node.get("items", {}))
        elif p in node.get("properties", {}):
            node = _resolve(node["properties"][p])
        elif isinstance(node.get("additionalProperties"), dict):
            node = _resolve(node["additionalProperties"])
        else:
            return None
    return node


def _required(path):
    node = _leaf_schema(path)
    return set(node.get("required", [])) if node else set()


def _out_of_range(path, value, schema):
    """Values outside the schema's bounds for this leaf."""
    out = []
    if "exclusiveMinimum" in schema:
        m = schema["exclusiveMinimum"]
        out += [m, m - 1.0]
    if "minimum" in schema:
        m = schema["minimum"]
        out.append(m - 1 if schema.get("type") == "integer" else m - abs(m) * 0.5 - 1e-3)
    if "maximum" in schema:
        out.append(schema["maximum"] * 10 + 1)
    if schema.get("type") == "integer":
        out += [2.5, 1e300, True]
    if "enum" in schema:
        out.append("bogus")
    return out


def mutations():
    """(label, mutated config, field that the message must name)."""
    rng = random.Random(SEED)
    out = []
    numeric = [(p, v) for p, v in _leaves(CONFIG) if isinstance(v, int | float)
               and not isinstance(v, bool)]
    for path, _v in numeric:
        for bad in (math.nan, math.inf, -math.inf, "abc", [1.0], {"x": 1}):
            out.append((f"{_name(path)}={bad!r}", path, bad, _name(path)))
    for path, value in _leaves(CONFIG):
        schema = _leaf_schema(path)
        if not schema:
            continue
        for bad in _out_of_range(path, value, schema):
            out.append((f"{_name(path)}={bad!r} (range)", path, bad, _name(path)))
    cases = []
    for label, path, bad, field in out:
        cfg = copy.deepcopy(CONFIG)
        _set(cfg, path, bad)
        cases.append((label, cfg, field))
    # deleted required keys, at every level
    for path, node in _objects(CONFIG):
        for key in sorted(_required(path) & set(node)):
            cfg = copy.deepcopy(CONFIG)
            _delete(cfg, (*path, key))
            cases.append((f"del {_name((*path, key))}", cfg, _name((*path, key))))
    # an unknown key at every level (a typo of an existing key)
    for path, node in _objects(CONFIG):
        if _leaf_schema(path) is None or not node:
            continue
        key = rng.choice(sorted(node)) + "_typo"
        cfg = copy.deepcopy(CONFIG)
        _set(cfg, (*path, key), 1.0)
        cases.append((f"unknown {_name((*path, key))}", cfg, _name((*path, key))))
    cases += cross_field_cases()
    return cases


def cross_field_cases():
    """What a schema cannot see: indices, windows, w_d < R, sizes, method domains."""
    edits = [
        ("fig3.speeds", [15.0], "fig4.points[1]"),
        ("fig5.overlaps", [0.5], "fig6.points[1]"),
        ("fig4.points", [0, 2, 4], "fig4.points[2]"),
        ("fig6.points", [7], "fig6.points[0]"),
        ("errata.rms_windows.max", 10000.0, "errata.rms_windows.max"),
        ("errata.rms_windows.min", 600.0, "errata.rms_windows.max"),
        ("fig3.sweep.min", 70.0, "fig3.sweep.max"),
        ("fig5.sweep.max", 400.0, "fig5.sweep.max"),
        ("fig5.overlaps", [0.5, 1.3, 2.0, 300.0], "fig5.overlaps[3]"),
        ("fig2.w_d", 300.0, "fig2.w_d"),
        ("baseline.w_d", 400.0, "baseline.w_d"),
        ("errata.speeds", [], "errata.speeds"),
        ("errata.overlap_speeds", [], "errata.overlap_speeds"),
        ("errata.zone_cases", [], "errata.zone_cases"),
        ("errata.zone_cases", [[0.05, 0]], "errata.zone_cases[0][1]"),
        ("errata.zone_cases", [[1e-9, 5]], "errata.zone_cases[0][0]"),
        ("solver.rtol", 0.5, "solver.rtol"),
        ("solver.rtol", 1e300, "solver.rtol"),
        ("solver.atol", 1.0, "solver.atol"),
        ("single.n_samples", 1_000_000_000, "single.n_samples"),
        ("single.t_end", 1e300, "single.t_end"),
        ("single.t_end", 0.1, "single.t_end"),
        ("periodic.dt_sample", 1e-7, "periodic.dt_sample"),
        ("fig7.a.revolutions", 1_000_000, "fig7.a.revolutions"),
        ("fig7.a.omega", 1e-9, "fig7.a"),
        ("fig8.omega", 1e-12, "fig8"),
        ("fig2.speed", 0.01, "fig2.speed"),  # mdtm outside its domain
        ("fig2.gamma", -0.1, "fig2.gamma"),
        ("fig2.t_end", 0.001, "fig2.t_end"),
        ("error_study.cases", {"slow": {"w_d": 3.0, "speed": 0.01}},
         "error_study.cases.slow.speed"),
        ("error_study.cases", {}, "error_study.cases"),
        ("error_study.gammas", [0.0, -0.01], "error_study.gammas[1]"),
        ("appendix_b.dt_ms", 1e-9, "appendix_b.dt_ms"),
        ("appendix_b.revolutions", 1e300, "appendix_b.revolutions"),
        ("fig3.sweep.n", 1e300, "fig3.sweep.n"),
        ("fig3.sweep.n", 10**9, "fig3.sweep.n"),
        ("baseline", [1, 2], "baseline"),
        ("baseline.kappa", 1e300, "baseline.kappa"),  # too stiff for any solver
        ("baseline.phi0", 1e300, "baseline.phi0"),  # no value mod 2 pi at this size
        ("baseline.rho", 1e300, "baseline.rho"),
        ("claims", "", "claims"),
        ("periodic.zone", "sideways", "periodic.zone"),
        ("single.vary", "kappa", "single.vary"),
        ("parameters.tables", ["2"], "parameters.tables[0]"),
        ("parameters.tables", [], "parameters.tables"),
        ("circuits.sshi.inversion", 1.0, "circuits.sshi.inversion"),
        ("circuits.sece.efficiency", 0.0, "circuits.sece.efficiency"),
        ("circuits.storage.capacitance_ratio", 0.0, "circuits.storage.capacitance_ratio"),
        ("circuits.diode_drop", -0.1, "circuits.diode_drop"),
        ("circuits.voltages", {"min": 3.0, "max": 0.1, "n": 4}, "circuits.voltages.max"),
        ("circuits.gain.w_d", [400.0], "circuits.gain.w_d"),
        ("circuits.gain.omega", {"min": 0.01, "max": 0.3, "n": 100000}, "circuits.gain"),
        ("circuits.speeds.omega", [1e-9], "circuits.speeds.omega"),
        ("circuits.charging.harvester", "nope", "circuits.charging.harvester"),
        ("circuits.charging.harvester", "/nonexistent/device.yaml",
         "circuits.charging.harvester"),
        ("circuits.charging.dt_sample", 1e-7, "circuits.charging.dt_sample"),
        ("circuits.method", "exact", "circuits.method"),
        ("modes.pluck.modes", [1, 10], "modes.pluck.modes"),  # the bimorph resolves 9
        ("modes.map.modes", [12], "modes.map.modes"),
        ("modes.pluck.modes", [0], "modes.pluck.modes[0]"),
        ("modes.pluck.modes", [2, 2], "modes.pluck.modes"),
        ("modes.method", "exact", "modes.method"),
        ("modes.pluck.overlap_mm", 25.0, "modes.pluck.overlap_mm"),  # beyond the rotor
        ("modes.pluck.window_ms", 0.01, "modes.pluck.window_ms"),  # inside the contact zone
        ("modes.map", {"rpm": {"min": 60.0, "max": 1200.0, "n": 100000},
                       "overlap_mm": {"min": 0.05, "max": 0.6, "n": 100000},
                       "revolutions": 20, "modes": [1, 4]}, "modes.map"),
        ("modes.pluck.rpm", 1e-9, "modes.pluck.rpm"),
    ]
    cases = []
    for dotted, value, field in edits:
        cfg = copy.deepcopy(CONFIG)
        node = cfg
        keys = dotted.split(".")
        for k in keys[:-1]:
            node = node[k]
        node[keys[-1]] = value
        cases.append((f"{dotted}={value!r} (cross-field)", cfg, field))
    return cases


CASES = mutations()


def test_there_are_enough_mutations():
    assert len(CASES) >= 200
    kinds = {label.split(" ")[0] for label, _c, _f in CASES}
    assert {"del", "unknown"} <= kinds


def test_every_mutation_is_refused_naming_the_field():
    """All mutations in one process (one schema load), as the workflow would see them."""
    missed, unnamed = [], []
    for label, cfg, field in CASES:
        try:
            validate_config(cfg, SCHEMA)
        except ConfigError as exc:
            if field not in str(exc) or "\n" in str(exc):
                unnamed.append((label, str(exc)))
        else:
            missed.append(label)
    assert missed == [], f"{len(missed)} invalid configs accepted: {missed[:10]}"
    assert unnamed == [], f"{len(unnamed)} refusals do not name the field: {unnamed[:5]}"


@pytest.mark.parametrize("path", ["config/config.yaml", ".test/config.yaml"])
def test_the_shipped_configs_are_valid(path):
    cfg = yaml.safe_load((ROOT / path).read_text())
    validate_config(cfg, SCHEMA)


def test_defaults_are_filled():
    cfg = copy.deepcopy(CONFIG)
    del cfg["baseline"]["phi0"], cfg["periodic"]["zone"]
    validate_config(cfg, SCHEMA)
    assert cfg["baseline"]["phi0"] == 0.0 and cfg["periodic"]["zone"] == "rising"


def test_one_home_per_scenario_list():
    """errata.speeds is gone (E5 reads fig3.speeds): the config validates without it, the
    other errata checks still run, and putting a second copy back is refused."""
    cfg = copy.deepcopy(CONFIG)
    assert "speeds" not in cfg["errata"]
    validate_config(cfg, SCHEMA)
    cfg["errata"]["speeds"] = [15.0]
    with pytest.raises(ConfigError, match=r"errata"):
        validate_config(cfg, SCHEMA)
    del cfg["errata"]["speeds"]
    cfg["errata"]["rms_windows"]["max"] = 1e4
    with pytest.raises(ConfigError, match=r"errata\.rms_windows\.max"):
        validate_config(cfg, SCHEMA)


def test_a_new_block_validates_through_its_schema_entry():
    """Room for design: (or any block): its schema entry is all it needs to be accepted, and
    it is checked like the rest (unknown keys, NaN)."""
    schema = copy.deepcopy(SCHEMA)
    schema["properties"]["design"] = {
        "type": "object", "additionalProperties": False,
        "properties": {"revolutions": {"$ref": "#/definitions/count"}}}
    cfg = copy.deepcopy(CONFIG)
    cfg["design"] = {"revolutions": 30}
    validate_config(cfg, schema)
    with pytest.raises(ConfigError, match="design"):
        validate_config({**cfg, "design": {"revolutions": 30}}, SCHEMA)
    for bad in ({"revolutions": math.nan}, {"revolution": 30}, {"revolutions": 1e300}):
        with pytest.raises(ConfigError, match=r"design\.revolution"):
            validate_config({**copy.deepcopy(CONFIG), "design": bad}, schema)


# --- the same refusals from snakemake itself ---------------------------------------------

SNAKEMAKE = shutil.which("snakemake") or str(Path(sys.executable).parent / "snakemake")


def _snakemake_dry(tmp_path, *extra):
    return subprocess.run([SNAKEMAKE, "-n", "--directory", str(tmp_path), "--snakefile",
                           str(ROOT / "Snakefile"), *extra], capture_output=True, text=True,
                          timeout=300)


@pytest.mark.skipif(not Path(SNAKEMAKE).exists(), reason="snakemake not installed")
@pytest.mark.parametrize(("how", "field"), [
    ("configfile", "fig4.points[1]"),  # fig3.speeds: [15.0] once failed in a rule's lambda
    ("override", "baseline.phi0"),  # NaN once reached the jobs as a ParameterError traceback
    ("replace", "single.t_end"),  # a deleted required key under --replace-workflow-config
])
def test_snakemake_refuses_before_any_job(tmp_path, how, field):
    cfg = copy.deepcopy(CONFIG)
    cfg["claims"] = str(ROOT / cfg["claims"])
    if how == "configfile":
        cfg["fig3"]["speeds"] = [15.0]
        extra = []
    elif how == "override":
        extra = ["--config", "baseline={phi0: .nan}"]  # merged into the configfile's
    else:
        del cfg["single"]["t_end"]
        extra = ["--replace-workflow-config"]
    path = tmp_path / "bad.yaml"
    path.write_text(yaml.safe_dump(cfg))
    out = _snakemake_dry(tmp_path, "--configfile", str(path), *extra)
    text = out.stdout + out.stderr
    assert out.returncode != 0
    assert field in text, text[-2000:]
    assert "Traceback" not in text
    assert "rule " not in out.stdout and "Job stats" not in text  # no job was planned
