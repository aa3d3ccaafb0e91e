# Interface circuits (issue 23): the baseline beam into a diode bridge, a storage capacitor,
# SECE and SSHI; the bridge's best sink voltage per speed; SECE and SSHI over the bridge
# across v_p and w_d; a harvester charging a capacitor in SI. `snakemake circuits`.
CIRCUITS = config["circuits"]
CIRCUIT_DIR = "results/tables/circuits"
CIRCUIT_TABLES = {
    "compare": f"{CIRCUIT_DIR}/compare.csv",
    "baseline_voltages": f"{CIRCUIT_DIR}/baseline_voltages.csv",
    "speeds": f"{CIRCUIT_DIR}/speeds.csv",
    "gain": f"{CIRCUIT_DIR}/gain.csv",
    "charging": f"{CIRCUIT_DIR}/charging.parquet",
}
CIRCUIT_FIGURES = ["circuits_compare", "circuits_voltage", "circuits_gain", "circuits_charging"]
CIRCUIT_SECTION = "results/report/circuit_section.html"


rule circuit_study:
    """One circuit study (plectrum.design.circuit_study): the bridge and SSHI against their
    sink voltage at the baseline speed, the bridge's best voltage per speed, SECE and SSHI
    over the bridge across v_p and w_d."""
    resources: **RESOURCES["design_studies"]
    group: "simulations"
    input:
        warm("taylor", "batch_taylor", "batch_exact"),
    output:
        f"{CIRCUIT_DIR}/{{study}}.csv",
    log:
        f"{LOGS}/circuits/{{study}}.log",
    benchmark:
        "results/benchmarks/circuits/{study}.tsv"
    wildcard_constraints:
        study="baseline_voltages|speeds|gain",
    params:
        code=NUMERICS,
        base=baseline(),
        circuits=CIRCUITS,
        zone=config["periodic"]["zone"],
        solver=solver(),
    script:
        "../scripts/circuit_study.py"


use rule circuit_study as circuit_compare with:
    input:
        warm("taylor"),
        voltages=CIRCUIT_TABLES["baseline_voltages"],
    output:
        CIRCUIT_TABLES["compare"],
    log:
        f"{LOGS}/circuits/compare.log",
    benchmark:
        "results/benchmarks/circuits/compare.tsv"


use rule circuit_study as circuit_charging with:
    input:
        warm("taylor"),
    output:
        CIRCUIT_TABLES["charging"],
    log:
        f"{LOGS}/circuits/charging.log",
    benchmark:
        "results/benchmarks/circuits/charging.tsv"


rule circuit_figures:
    """The circuit figures from the tables (no simulation)."""
    resources: **RESOURCES["design_figures"]
    group: "summary"
    input:
        **CIRCUIT_TABLES,
    output:
        **{f: report(f"results/figures/{f}.png", caption=f"../report/{f}.rst",
                     category="Beyond the paper") for f in CIRCUIT_FIGURES},
        pdf=expand("results/figures/{f}.pdf", f=CIRCUIT_FIGURES),
    log:
        f"{LOGS}/circuits/figures.log",
    params:
        code=PLOTTING + code_hash("presentation.circuit_plots"),
        circuits=CIRCUITS,
    script:
        "../scripts/circuit_figures.py"


rule circuit_section:
    """The report's circuit section (HTML fragment, figures embedded)."""
    resources: **RESOURCES["design_section"]
    group: "summary"
    input:
        **CIRCUIT_TABLES,
        figures=expand("results/figures/{f}.png", f=CIRCUIT_FIGURES),
    output:
        CIRCUIT_SECTION,
    log:
        f"{LOGS}/circuits/section.log",
    params:
        code=code_hash("presentation.circuit_report", "presentation.design_report", "tables"),
        circuits=CIRCUITS,
        base=baseline(),
        captions=CAPTIONS,
    script:
        "../scripts/circuit_section.py"


rule circuits:
    """`snakemake circuits`: every circuit table, figure and the report section."""
    input:
        expand("results/figures/{f}.{ext}", f=CIRCUIT_FIGURES, ext=["png", "pdf"]),
        CIRCUIT_SECTION,
