RMS_POINTS = POINT_TABLES  # E1 looks at every named pluck; the claims pick theirs
ERRATA = {name: f"results/tables/errata/{name}.csv" for name in (
    "zone_comparison", "phase_comparison", "laplace_coefficients", "speed_parametrisation",
    "critical_overlap")}


rule errata_rms_window:
    """E1: RMS voltage against the window length for the Fig. 4 and Fig. 6 plucks."""
    resources: **RESOURCES["errata_rms_window"]
    group: "summary"
    input:
        points=RMS_POINTS,
        claims=CLAIMS,
    output:
        "results/tables/errata/rms_window.csv",
    log:
        f"{LOGS}/errata_rms_window.log",
    params:
        code=NUMERICS,
        windows=config["errata"]["rms_windows"],
    script:
        "../scripts/errata_rms_window.py"


rule errata:
    """E2-E6: simulations that settle the paper's ambiguities (one small table each)."""
    resources: **RESOURCES["errata"]
    group: "simulations"
    input:
        warm("rk", "mdtm"),  # E6 (laplace_coefficients): the paper's series
    output:
        **ERRATA,
    log:
        f"{LOGS}/errata.log",
    benchmark:
        "results/benchmarks/errata/errata.tsv"
    params:
        code=NUMERICS,
        base=baseline(),
        errata=config["errata"],
        speeds=config["fig3"]["speeds"],  # E5 compares the Fig. 3 speeds (one home)
        solver=solver(),
    script:
        "../scripts/errata.py"


rule scorecard:
    """Every claim of config/paper_claims.yaml measured from the tables, with its verdict."""
    resources: **RESOURCES["scorecard"]
    group: "summary"
    input:
        claims=CLAIMS,
        # this run's tables: a claim whose scenario is in none of them is "not evaluated"
        tables=sorted(set(figure_tables() + POINT_TABLES))
        + ["results/tables/errata/rms_window.csv"],
    output:
        "results/tables/scorecard.csv",
    log:
        f"{LOGS}/scorecard.log",
    params:
        code=code_hash("presentation.scorecard", "presentation.analysis", "tables"),
        # the claims file as configured, for the table's metadata (a label, not an input)
        provenance={"claims": config["claims"]},
    script:
        "../scripts/scorecard.py"


rule report:
    """The replication report: one self-contained HTML page."""
    resources: **RESOURCES["report"]
    group: "summary"
    input:
        scorecard="results/tables/scorecard.csv",
        claims=CLAIMS,
        figures=expand("results/figures/{fig}.png", fig=FIGURES),
        captions=expand("results/figures/{fig}.rst", fig=FIGURES),
        errata=list(ERRATA.values()) + ["results/tables/errata/rms_window.csv"],
        horizons=expand("results/tables/error_study/{c}_horizon.csv",
                        c=list(config["error_study"]["cases"])),
        parameters=PARAMETER_TABLES,
        design=DESIGN_SECTION,  # "Beyond the paper" (design.smk)
        circuits=CIRCUIT_SECTION,  # its interface circuits (circuits.smk)
        modes=MODES_SECTION,  # more than one beam mode (modes.smk)
    output:
        page=REPORT_PAGE,
        # wall times apart from the page, so two runs' pages compare byte for byte
        timings="results/report/timings.html",
    log:
        f"{LOGS}/report.log",
    params:
        code=code_hash("presentation.report", "presentation.scorecard", "physical", "tables"),
        config=config,
        overrides=dict(workflow.config_settings.config),
        # relative to the working directory: a moved checkout is not a changed config
        configfiles=[os.path.relpath(str(f)) for f in workflow.config_settings.configfiles],
    script:
        "../scripts/report.py"
