import os

from snakemake.utils import validate

validate(config, "../schemas/config.schema.yaml")

# one numba cache per working directory; the warm-up job fills it before parallel jobs run
os.environ.setdefault("NUMBA_CACHE_DIR", os.path.abspath(".numba_cache"))

FIGURES = ["fig2", "fig3", "fig4", "fig5", "fig6", "fig7", "fig8"]
WARMUP = "results/.numba_warmup"


def baseline(**changes):
    return {**config["baseline"], **changes}


def solver():
    return config["solver"]


rule numba_warmup:
    output:
        touch(WARMUP),
    log:
        "results/logs/numba_warmup.log",
    script:
        "../scripts/warmup.py"
