rule numba_warmup:
    """Compile every numba kernel once, so parallel jobs load it from the cache."""
    resources: **RESOURCES["numba_warmup"]
    output:
        touch(WARMUP),
    log:
        f"{LOGS}/numba_warmup.log",
    benchmark:
        "results/benchmarks/numba_warmup/numba_warmup.tsv"
    params:
        code=NUMERICS,
    script:
        "../scripts/warmup.py"
