# More than one beam mode (issue 37): the device of `harvester` plucked with N bending modes
# (its series, a convergence table over N) and its design map with a few mode counts, in SI.
# `snakemake modes`.
MODES = config["modes"]
MODES_DIR = "results/tables/modes"
MODES_TABLES = {
    "series": f"{MODES_DIR}/pluck_series.parquet",
    "convergence": f"{MODES_DIR}/convergence.csv",
    "maps": f"{MODES_DIR}/maps.parquet",
}
MODES_FIGURES = ["modes_pluck", "modes_convergence", "modes_map"]
MODES_SECTION = "results/report/modes_section.html"


rule modes_study:
    """One table of the modes study (plectrum.design.modes_study): the pluck's series with
    each mode count, the convergence over N, or the design maps."""
    resources: **RESOURCES["design_studies"]
    group: "simulations"
    input:
        harvester=HARVESTER,
        warm=warm(MODES["method"], "batch_taylor", "batch_exact"),
    output:
        f"{MODES_DIR}/{{table}}",
    log:
        f"{LOGS}/modes/{{table}}.log",
    benchmark:
        "results/benchmarks/modes/{table}.tsv"
    wildcard_constraints:
        table="pluck_series.parquet|convergence.csv|maps.parquet",
    params:
        code=NUMERICS,
        harvester=lambda w: file_hash(HARVESTER),
        modes=MODES,
        design=config["design"],
        solver=solver(),
    script:
        "../scripts/modes_study.py"


rule modes_figures:
    """The modes figures from the tables (no simulation)."""
    resources: **RESOURCES["design_figures"]
    group: "summary"
    input:
        **MODES_TABLES,
    output:
        **{f: f"results/figures/{f}.png" for f in MODES_FIGURES},
        pdf=expand("results/figures/{f}.pdf", f=MODES_FIGURES),
    log:
        f"{LOGS}/modes/figures.log",
    params:
        code=PLOTTING + code_hash("presentation.modes_plots", "presentation.design_plots"),
        modes=MODES,
    script:
        "../scripts/modes_figures.py"


rule modes_section:
    """The report's modes section (HTML fragment, figures embedded, captions from the
    tables)."""
    resources: **RESOURCES["design_section"]
    group: "summary"
    input:
        **MODES_TABLES,
        figures=expand("results/figures/{f}.png", f=MODES_FIGURES),
    output:
        MODES_SECTION,
    log:
        f"{LOGS}/modes/section.log",
    params:
        code=code_hash("presentation.modes_report", "presentation.design_report", "tables"),
        modes=MODES,
    script:
        "../scripts/modes_section.py"


rule modes:
    """`snakemake modes`: the modes tables, figures and the report section."""
    input:
        expand("results/figures/{f}.{ext}", f=MODES_FIGURES, ext=["png", "pdf"]),
        MODES_SECTION,
