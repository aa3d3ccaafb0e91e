rule periodic:
    """Figs. 7a, 7b and 8: periodic plucking from rest."""
    resources: **RESOURCES["periodic"]
    group: "simulations"
    input:
        warm("rk"),
    output:
        series="results/tables/periodic/{case}.parquet",
        passes="results/tables/periodic/{case}_passes.csv",
    log:
        f"{LOGS}/periodic_{{case}}.log",
    benchmark:
        "results/benchmarks/periodic/{case}.tsv"
    params:
        code=NUMERICS,
        base=baseline(),
        case=lambda w: PERIODIC_CASES[w.case],
        zone=config["periodic"]["zone"],
        dt_sample=config["periodic"]["dt_sample"],
        solver=solver(),
    wildcard_constraints:
        case="|".join(PERIODIC_CASES),
    script:
        "../scripts/periodic.py"
