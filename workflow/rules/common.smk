# Config validation and the helpers every stage uses (no rules here).
import glob
import hashlib
import importlib.util
import os
import time

import sys

from plectrum.warmup import FAMILIES as WARMUP_FAMILIES

# schema + finite numbers + cross-field and size checks: one error naming the field, no job run
# (workflow/config_check.py: the config's check lives beside the workflow it describes)
_WORKFLOW_DIR = os.path.join(os.path.dirname(os.path.abspath(workflow.main_snakefile)), "workflow")
sys.path.insert(0, _WORKFLOW_DIR)
from config_check import validate_config  # noqa: E402

validate_config(config, os.path.join(_WORKFLOW_DIR, "schemas", "config.schema.yaml"))

# One numba cache per checkout: importing plectrum above set NUMBA_CACHE_DIR (a folder keyed
# by the library's source hash) and every job inherits it; the warm-up job fills it first.

# files of the workflow itself (not results): found beside the Snakefile, so --directory
# works, and named relative to the working directory, so a finished workflow copied to
# another folder finds its inputs under the same names (an absolute path would rerun a job)
SOURCE = os.path.dirname(os.path.abspath(workflow.main_snakefile))


def source_path(*parts):
    """A file of the checkout, relative to the working directory."""
    return os.path.relpath(os.path.join(SOURCE, *parts))


CLAIMS = source_path(config["claims"])
CAPTIONS = source_path("workflow", "report")


def harvester_file(name):
    """The device file of the design study: relative to the working directory if it is
    there, else to the checkout (config/harvesters/...)."""
    return name if os.path.isabs(name) or os.path.exists(name) else source_path(name)


HARVESTER = harvester_file(config["harvester"])
try:  # a bad device file stops the run before any job, naming the file and the field
    from plectrum.physical import load_device  # the schema, without the numba kernels

    load_device(HARVESTER)
except ValueError as exc:
    raise ValueError(f"config harvester={config['harvester']!r}: {exc}") from None


FIGURES = list(config["figures"])  # the figure registry, config/figures.yaml
WARMUP = "results/.numba_warmup"  # one marker per kernel family: results/.numba_warmup/<family>
LOGS = "results/logs"
REPORT_PAGE = "results/report/index.html"
RUN_STARTED = time.time()  # onsuccess (Snakefile) names the report if this run built it
TABLES = "results/tables"


def _sources(name):
    """The source files of plectrum module or package ``name`` (dotted, e.g. "tables",
    "presentation.plotting", "design"): a package is every module in it."""
    spec = importlib.util.find_spec(f"plectrum.{name}")
    if spec.submodule_search_locations:
        folder = spec.submodule_search_locations[0]
        return sorted(glob.glob(os.path.join(folder, "**", "*.py"), recursive=True))
    return [spec.origin]


def _files_hash(paths):
    h = hashlib.sha256()
    for path in paths:
        h.update(os.path.relpath(path, LIBRARY).encode())
        with open(path, "rb") as fh:
            h.update(fh.read())
    return h.hexdigest()[:16]


def code_hash(*modules):
    """Hash of plectrum modules' source: a params entry, so editing the library reruns the
    jobs that use it (Snakemake's code trigger sees only the rule's own script)."""
    return _files_hash(path for name in modules for path in _sources(name))


def warm(*families):
    """The warm-up markers of the kernel families a rule's job calls (plectrum.warmup): the
    rule's input, so the job starts once those kernels are in the cache, and a target compiles
    only the families of its own jobs."""
    unknown = sorted(set(families) - set(WARMUP_FAMILIES))
    if unknown:
        raise ValueError(f"unknown warm-up families {unknown}: one of {list(WARMUP_FAMILIES)}")
    return [f"{WARMUP}/{f}" for f in families]


def map_families(method, gammas, single=False):
    """The kernel families of plectrum.design.simulate_cells for a map whose cells take the
    gammas given: gamma = 0 cells in the exact batch kernel (method auto or exact), the rest
    through periodic_pluck with taylor; ``single``: the one-pluck energy beside it
    (linear.sweep at gamma = 0, taylor otherwise)."""
    exact = method in ("auto", "exact")
    fams = {"batch_exact"} if exact and 0.0 in gammas else set()
    if not exact or any(g != 0.0 for g in gammas):
        fams.add("taylor")
    if single:
        fams.add("sweep_exact" if 0.0 in gammas else "taylor")
    return sorted(fams)


def grid_gammas(spec):
    """The gammas of a grid's cells, as far as the families care: a gamma axis may hold both
    zero and non-zero values."""
    return [0.0, 1.0] if "gamma" in spec["axes"] else [config["baseline"]["gamma"]]


def file_hash(path):
    with open(path, "rb") as fh:
        return hashlib.sha256(fh.read()).hexdigest()[:16]


# Every library module that computes: all but the presentation folder (tables to figures and
# pages) and the package's entry points. Editing any of them reruns the simulations; editing
# plectrum/presentation/ reruns only figure and report jobs. A folder rule, so a new
# presentation module cannot be forgotten (docs/architecture.md, "The library").
LIBRARY = os.path.dirname(importlib.util.find_spec("plectrum").origin)
ENTRY_POINTS = {"__init__.py", "__main__.py", "cli.py", "warmup.py"}  # top level only
NUMERICS = _files_hash(sorted(
    f for f in glob.glob(os.path.join(LIBRARY, "**", "*.py"), recursive=True)
    if os.path.relpath(f, LIBRARY).split(os.sep)[0] != "presentation"
    and os.path.relpath(f, LIBRARY) not in ENTRY_POINTS))
PARAMETER_TABLES = expand("results/tables/parameters/table_{t}.csv",
                          t=config["parameters"]["tables"])
PLOTTING = code_hash("presentation.plotting", "presentation.analysis", "tables")


def baseline(**changes):
    return {**config["baseline"], **changes}


def solver():
    return config["solver"]


# --- scenarios: each list has one home in config/config.yaml -------------------------------
PERIODIC_CASES = {**config["fig7"], "fig8": config["fig8"]}  # Figs. 7a, 7b, 8
POINT_LISTS = {"speed": "speeds", "w_d": "overlaps"}  # the config key of each axis' points
SWEEP_FIGURES = [f for f, c in config.items() if isinstance(c, dict) and "axis" in c]


def sweep_points(fig):
    """The named points S1..Sn of a sweep figure's scenario (fig3: speeds, fig5: overlaps)."""
    return config[fig][POINT_LISTS[config[fig]["axis"]]]


def point_scenario(fig, i):
    """(baseline, speed) of point S{i}: the sweep's axis set to the point's value, the rest
    from the baseline (speed: v_p = R omega, through omega at fixed R)."""
    axis, value = config[fig]["axis"], sweep_points(fig)[int(i) - 1]
    if axis == "speed":
        return baseline(), value
    b = baseline(**{axis: value})
    return b, b["R"] * b["omega"]


# every named pluck S1..Sn of every sweep scenario (full-length series)
POINT_TABLES = [f"{TABLES}/{fig}/S{i}.parquet" for fig in SWEEP_FIGURES
                for i in range(1, len(sweep_points(fig)) + 1)]


def config_path(dotted):
    node = config
    for key in dotted.split("."):
        node = node[key]
    return node


def expand_tables(spec):
    """One table entry of the figure registry -> a path or a list of paths (results/tables)."""
    if isinstance(spec, str):
        return os.path.join(TABLES, spec)
    if isinstance(spec, list):
        return [os.path.join(TABLES, s) for s in spec]
    if "each" in spec:
        names = [spec["pattern"].format(i=i) for i in range(1, len(config_path(spec["each"])) + 1)]
    elif "pick" in spec:
        names = [spec["pattern"].format(i=p + 1) for p in config_path(spec["pick"])]
    else:
        names = [spec["pattern"].format(key=k) for k in config_path(spec["keys"])]
    return [os.path.join(TABLES, n) for n in names]


FIGURE_INPUTS = {fig: {name: expand_tables(spec)
                       for name, spec in config["figures"][fig]["tables"].items()}
                 for fig in FIGURES}


def figure_tables():
    """Every table a figure reads (the scorecard's candidates), sorted."""
    return sorted({f for inputs in FIGURE_INPUTS.values() for v in inputs.values()
                   for f in ([v] if isinstance(v, str) else v)})
