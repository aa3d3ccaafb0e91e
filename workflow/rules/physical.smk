rule parameters:
    """Tables 1 and A1 -> natural frequency, modal quantities, C_p, theta, eqs. (4)-(5)."""
    resources: **RESOURCES["parameters"]
    group: "simulations"
    output:
        "results/tables/parameters/table_{table}.csv",
    log:
        f"{LOGS}/parameters_{{table}}.log",
    benchmark:
        "results/benchmarks/parameters/{table}.tsv"
    params:
        code=NUMERICS,
        base=baseline(),
        length_scale=config["parameters"]["length_scale_m"],
    wildcard_constraints:
        table="1|A1",
    script:
        "../scripts/parameters.py"


rule appendix_b:
    """Fig. A1: the Table A1 harvester plucked periodically, in SI units (model only)."""
    resources: **RESOURCES["appendix_b"]
    group: "simulations"
    input:
        warm("rk"),
    output:
        series="results/tables/figA1/series.parquet",
        passes="results/tables/figA1/passes.csv",
    log:
        f"{LOGS}/appendix_b.log",
    benchmark:
        "results/benchmarks/appendix_b/appendix_b.tsv"
    params:
        code=NUMERICS,
        base=baseline(),
        length_scale=config["parameters"]["length_scale_m"],
        case=config["appendix_b"],
        solver=solver(),
    script:
        "../scripts/appendix_b.py"
