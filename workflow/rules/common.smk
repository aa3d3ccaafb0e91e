# Config validation and the helpers every stage uses (no rules here).
import hashlib
import importlib.util
import os

from plectrum.validation import validate_config

# schema + finite numbers + cross-field and size checks: one error naming the field, no job run
validate_config(config, os.path.join(os.path.dirname(os.path.abspath(workflow.main_snakefile)),
                                     "workflow", "schemas", "config.schema.yaml"))

# one numba cache per working directory; the warm-up job fills it before parallel jobs run
os.environ.setdefault("NUMBA_CACHE_DIR", os.path.abspath(".numba_cache"))

# files of the workflow itself (not results): relative to the Snakefile, so --directory works
SOURCE = os.path.dirname(os.path.abspath(workflow.main_snakefile))
CLAIMS = os.path.join(SOURCE, config["claims"])
CAPTIONS = os.path.join(SOURCE, "workflow", "report")

FIGURES = ["fig2", "fig3", "fig4", "fig5", "fig6", "fig7", "fig8", "figA1", "mdtm_error"]
WARMUP = "results/.numba_warmup"
LOGS = "results/logs"


def code_hash(*modules):
    """Hash of plectrum modules' source: a params entry, so editing the library reruns the
    jobs that use it (Snakemake's code trigger sees only the rule's own script)."""
    h = hashlib.sha256()
    for name in modules:
        with open(importlib.util.find_spec(f"plectrum.{name}").origin, "rb") as fh:
            h.update(fh.read())
    return h.hexdigest()[:16]


NUMERICS = code_hash("parameters", "contact", "model", "rk", "dtm", "engine", "pade",
                     "simulate", "accuracy", "tables")
PARAMETER_TABLES = expand("results/tables/parameters/table_{t}.csv",
                          t=config["parameters"]["tables"])
PLOTTING = code_hash("plotting", "tables")


def baseline(**changes):
    return {**config["baseline"], **changes}


def solver():
    return config["solver"]


def periodic_case(w):
    return config["fig8"] if w.case == "fig8" else config["fig7"][w.case]


def sweep_points(fig):
    """The named points S1..Sn of a sweep figure, on their fine contact-phase grid."""
    n = len(config[fig]["speeds" if fig == "fig3" else "overlaps"])
    return [f"results/tables/{fig}/S{i}_contact.parquet" for i in range(1, n + 1)]


def grid_points(fig, src):
    return [f"results/tables/{src}/S{i + 1}.parquet" for i in config[fig]["points"]]


FIGURE_INPUTS = {
    "fig2": {m + s: f"results/tables/fig2/{m}{s}.parquet"
             for m in ("rk", "mdtm") for s in ("", "_contact")},
    "fig3": {"points": sweep_points("fig3"), "sweep": "results/tables/fig3/sweep.csv"},
    "fig4": {"points": grid_points("fig4", "fig3")},
    "fig5": {"points": sweep_points("fig5"), "sweep": "results/tables/fig5/sweep.csv"},
    "fig6": {"points": grid_points("fig6", "fig5")},
    "fig7": {"series": expand("results/tables/periodic/{c}.parquet", c=["a", "b"]),
             "revolutions": expand("results/tables/periodic/{c}_revolutions.csv",
                                   c=["a", "b"])},
    "fig8": {"series": ["results/tables/periodic/fig8.parquet"],
             "revolutions": ["results/tables/periodic/fig8_revolutions.csv"]},
    "figA1": {"series": "results/tables/figA1/series.parquet",
              "revolutions": "results/tables/figA1/revolutions.csv"},
    "mdtm_error": {
        "errors": expand("results/tables/error_study/{c}.parquet",
                         c=list(config["error_study"]["cases"])),
        "horizons": expand("results/tables/error_study/{c}_horizon.csv",
                           c=list(config["error_study"]["cases"])),
    },
}
