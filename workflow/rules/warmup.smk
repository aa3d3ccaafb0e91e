rule numba_warmup:
    """Compile one kernel family (plectrum.warmup.FAMILIES) into the shared numba cache, so the
    parallel jobs that use it load it instead of compiling it at once. Each rule that computes
    asks for the families it calls (warm(...) in common.smk), so a target compiles only what
    its own jobs run."""
    resources: **RESOURCES["numba_warmup"]
    output:
        touch(f"{WARMUP}/{{family}}"),
    log:
        f"{LOGS}/numba_warmup/{{family}}.log",
    benchmark:
        "results/benchmarks/numba_warmup/{family}.tsv"
    wildcard_constraints:
        family="|".join(WARMUP_FAMILIES),
    params:
        code=NUMERICS,
    script:
        "../scripts/warmup.py"
