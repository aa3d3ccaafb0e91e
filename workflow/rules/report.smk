RMS_POINTS = grid_points("fig4", "fig3") + grid_points("fig6", "fig5")  # Figs. 4 and 6
ERRATA = {name: f"results/tables/errata/{name}.csv" for name in (
    "zone_comparison", "phase_comparison", "laplace_coefficients", "speed_parametrisation",
    "critical_overlap")}


rule errata_rms_window:
    """E1: RMS voltage against the window length for the Fig. 4 and Fig. 6 plucks."""
    input:
        points=RMS_POINTS,
        claims=CLAIMS,
    output:
        "results/tables/errata/rms_window.csv",
    log:
        f"{LOGS}/errata_rms_window.log",
    params:
        code=NUMERICS + code_hash("errata"),
        windows=config["errata"]["rms_windows"],
    script:
        "../scripts/errata_rms_window.py"


rule errata:
    """E2-E6: simulations that settle the paper's ambiguities (one small table each)."""
    input:
        WARMUP,
    output:
        **ERRATA,
    log:
        f"{LOGS}/errata.log",
    benchmark:
        "results/benchmarks/errata/errata.tsv"
    params:
        code=NUMERICS + code_hash("errata"),
        base=baseline(),
        errata=config["errata"],
        solver=solver(),
    script:
        "../scripts/errata.py"


rule scorecard:
    """Every claim of config/paper_claims.yaml measured from the tables, with its verdict."""
    input:
        claims=CLAIMS,
        tables=lambda w: sorted(set(
            [f for fig in FIGURES for v in FIGURE_INPUTS[fig].values()
             for f in ([v] if isinstance(v, str) else v)]
            + ["results/tables/errata/rms_window.csv"])),
    output:
        "results/tables/scorecard.csv",
    log:
        f"{LOGS}/scorecard.log",
    params:
        code=code_hash("scorecard", "tables"),
    script:
        "../scripts/scorecard.py"


rule report:
    """The replication report: one self-contained HTML page."""
    input:
        scorecard="results/tables/scorecard.csv",
        claims=CLAIMS,
        figures=expand("results/figures/{fig}.png", fig=FIGURES),
        errata=list(ERRATA.values()) + ["results/tables/errata/rms_window.csv"],
        horizons=expand("results/tables/error_study/{c}_horizon.csv",
                        c=list(config["error_study"]["cases"])),
        parameters=PARAMETER_TABLES,
        design=DESIGN_SECTION,  # "Beyond the paper" (design.smk)
    output:
        "results/report/index.html",
    log:
        f"{LOGS}/report.log",
    params:
        code=code_hash("report", "tables"),
        config=config,
        captions=CAPTIONS,
    script:
        "../scripts/report.py"
