rule error_study:
    """Errors of mdtm (each Pade order) and taylor against a tight RK run, per case."""
    resources: **RESOURCES["error_study"]
    group: "simulations"
    input:
        warm("rk", "taylor", "mdtm"),
    output:
        errors="results/tables/error_study/{case}.parquet",
        horizons="results/tables/error_study/{case}_horizon.csv",
    log:
        f"{LOGS}/error_study_{{case}}.log",
    benchmark:
        "results/benchmarks/error_study/{case}.tsv"
    params:
        code=NUMERICS,
        base=lambda w: baseline(w_d=config["error_study"]["cases"][w.case]["w_d"]),
        speed=lambda w: config["error_study"]["cases"][w.case]["speed"],
        study={k: v for k, v in config["error_study"].items() if k != "cases"},
    script:
        "../scripts/error_study.py"
