rule numba_warmup:
    """Compile every numba kernel once, so parallel jobs load it from the cache."""
    output:
        touch(WARMUP),
    log:
        f"{LOGS}/numba_warmup.log",
    params:
        code=NUMERICS,
    script:
        "../scripts/warmup.py"
