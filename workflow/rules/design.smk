# Beyond the paper (issue 13): design maps over omega x w_d, load and coupling, nonlinearity,
# Sobol sensitivity and a constrained best design. Every grid map is split into
# config["design"]["chunks"] jobs and gathered (byte-identical for any number of chunks).
DESIGN = config["design"]
DESIGN_DIR = "results/tables/design"
DESIGN_GRIDS = {"map": DESIGN["zones"], "load": DESIGN["zones"][:1],
                "gamma": DESIGN["zones"][:1]}
DESIGN_MAPS = [f"{DESIGN_DIR}/{s}_{z}.parquet" for s, zs in DESIGN_GRIDS.items() for z in zs]
DESIGN_FIGURES = ["design_pattern_map", "design_power_map", "design_optimum_omega",
                  "design_load", "design_gamma", "design_sensitivity", "design_optimum",
                  "design_robust", "design_device"]
DESIGN_TABLES = {
    "maps": DESIGN_MAPS,
    "si": f"{DESIGN_DIR}/si_load_speed.csv",
    "gamma_single": f"{DESIGN_DIR}/gamma_single.csv",
    "paper_points": f"{DESIGN_DIR}/paper_points.csv",
    "sobol": f"{DESIGN_DIR}/sobol_indices.csv",
    "optimum": f"{DESIGN_DIR}/optimum.csv",
    "optimum_grid": f"{DESIGN_DIR}/optimum_grid.csv",
    "robust": f"{DESIGN_DIR}/robust_profile.csv",
    "refined": [f"{DESIGN_DIR}/map_{z}_refined.parquet" for z in DESIGN_GRIDS["map"]],
    "device": f"{DESIGN_DIR}/device_map.parquet",
}

DESIGN_SECTION = "results/report/design_section.html"


# each grid study's spec (axes from config, first outer) for plectrum.design.grid_map
DESIGN_GRID_SPECS = {
    "map": {"axes": {"omega": DESIGN["map"]["omega"], "w_d": DESIGN["map"]["w_d"]},
            "revolutions": DESIGN["map"]["revolutions"], "method": DESIGN["method"],
            "single_t_end": None, "check": DESIGN["map"].get("check", False)},
    "load": {"axes": {"rho": DESIGN["load"]["rho"], "theta_e": DESIGN["load"]["theta_e"]},
             "revolutions": DESIGN["load"]["revolutions"], "method": DESIGN["method"],
             "single_t_end": DESIGN["load"]["t_single"]},
    "gamma": {"axes": {"gamma": DESIGN["gamma"]["gammas"], "omega": DESIGN["gamma"]["omega"]},
              "revolutions": DESIGN["gamma"]["revolutions"], "method": "taylor",
              "single_t_end": None},
}


GAMMA0 = [config["baseline"]["gamma"]]
DESIGN_STUDY_FAMILIES = {  # plectrum.design's studies (design_studies.py)
    "si_load_speed": map_families(DESIGN["method"], GAMMA0),
    "paper_points": map_families(DESIGN["method"], GAMMA0),
    "gamma_single": ["taylor"],
}


rule design_chunk:
    """One chunk of a grid map: periodic plucking from rest, one row per cell."""
    resources: **RESOURCES["design_chunk"]
    input:
        # check: every cell again by taylor in the batch kernel (design.check_convergence)
        lambda w: warm(*map_families(DESIGN_GRID_SPECS[w.study]["method"],
                                        grid_gammas(DESIGN_GRID_SPECS[w.study]),
                                        DESIGN_GRID_SPECS[w.study]["single_t_end"] is not None),
                       *(["batch_taylor"] if DESIGN_GRID_SPECS[w.study].get("check") else [])),
    output:
        f"{DESIGN_DIR}/chunks/{{study}}_{{zone}}/{{chunk}}.parquet",
    log:
        f"{LOGS}/design/{{study}}_{{zone}}_{{chunk}}.log",
    benchmark:
        "results/benchmarks/design/{study}_{zone}_{chunk}.tsv"
    wildcard_constraints:
        study="map|load|gamma",
        zone="rising|symmetric",
        chunk=r"\d+",
    params:
        code=NUMERICS,
        base=baseline(),
        grid=lambda w: DESIGN_GRID_SPECS[w.study],
        n_chunks=DESIGN["chunks"],
        dt_sample=DESIGN["dt_sample"],
        transient=DESIGN["transient"],
        fragile_margin=DESIGN["fragile_margin"],
        solver=solver(),
    script:
        "../scripts/design_chunk.py"


rule design_gather:
    """All chunks of one map, in order, as one table with its provenance."""
    resources: **RESOURCES["design_gather"]
    group: "summary"
    input:
        lambda w: expand(f"{DESIGN_DIR}/chunks/{w.study}_{w.zone}/{{c}}.parquet",
                         c=range(DESIGN["chunks"])),
    output:
        f"{DESIGN_DIR}/{{study}}_{{zone}}.parquet",
    log:
        f"{LOGS}/design/gather_{{study}}_{{zone}}.log",
    wildcard_constraints:
        study="map|load|gamma",
        zone="rising|symmetric",
    params:
        code=NUMERICS,
    script:
        "../scripts/design_gather.py"


rule design_studies:
    """The small studies: SI load x speed, single plucks against gamma, the paper's points."""
    resources: **RESOURCES["design_studies"]
    group: "simulations"
    input:
        lambda w: warm(*DESIGN_STUDY_FAMILIES[w.study]),
    output:
        f"{DESIGN_DIR}/{{study}}.csv",
    log:
        f"{LOGS}/design/{{study}}.log",
    benchmark:
        "results/benchmarks/design/{study}.tsv"
    wildcard_constraints:
        study="si_load_speed|gamma_single|paper_points",
    params:
        code=NUMERICS,
        base=baseline(),
        design=DESIGN,
        solver=solver(),
    script:
        "../scripts/design_studies.py"


rule design_sensitivity:
    """Sobol first- and total-order indices (SALib) with bootstrap confidence intervals."""
    resources: **RESOURCES["design_sensitivity"]
    group: "simulations"
    input:
        warm("batch_taylor"),  # the Sobol model: every cell in the batch kernel (method taylor)
    output:
        indices=DESIGN_TABLES["sobol"],
        samples=f"{DESIGN_DIR}/sobol_samples.parquet",
    log:
        f"{LOGS}/design/sensitivity.log",
    benchmark:
        "results/benchmarks/design/sensitivity.tsv"
    params:
        code=NUMERICS,
        base=baseline(),
        design=DESIGN,
        solver=solver(),
    script:
        "../scripts/design_sensitivity.py"


rule design_optimum:
    """Best design under the limits (differential evolution + polish) and its grid check."""
    resources: **RESOURCES["design_optimum"]
    group: "simulations"
    input:  # the polish's convergence check runs taylor in the batch kernel
        warm(*map_families(DESIGN["method"], GAMMA0), "exact", "batch_taylor"),
    output:
        optimum=DESIGN_TABLES["optimum"],
        grid=DESIGN_TABLES["optimum_grid"],
        robust=DESIGN_TABLES["robust"],
    log:
        f"{LOGS}/design/optimum.log",
    benchmark:
        "results/benchmarks/design/optimum.tsv"
    params:
        code=NUMERICS,
        base=baseline(),
        design=DESIGN,
        solver=solver(),
    script:
        "../scripts/design_optimum.py"


rule design_refine:
    """A map's stripes resolved: a finer omega grid wherever neighbouring cells differ (in
    the summary group: it reads a gathered map, as the figures do)."""
    resources: **RESOURCES["design_studies"]
    group: "summary"
    input:
        grid=f"{DESIGN_DIR}/map_{{zone}}.parquet",
        warm=warm(*map_families(DESIGN["method"], GAMMA0)),
    output:
        f"{DESIGN_DIR}/map_{{zone}}_refined.parquet",
    log:
        f"{LOGS}/design/refine_{{zone}}.log",
    benchmark:
        "results/benchmarks/design/refine_{zone}.tsv"
    wildcard_constraints:
        zone="rising|symmetric",
    params:
        code=NUMERICS,
        base=baseline(),
        design=DESIGN,
        solver=solver(),
    script:
        "../scripts/design_refine.py"


rule design_device:
    """The device file's design map in SI (rpm x overlap, with its speed band)."""
    resources: **RESOURCES["design_studies"]
    group: "simulations"
    input:
        harvester=HARVESTER,
        warm=warm(*map_families(DESIGN["method"], GAMMA0)),
    output:
        DESIGN_TABLES["device"],
    log:
        f"{LOGS}/design/device.log",
    benchmark:
        "results/benchmarks/design/device.tsv"
    params:
        code=NUMERICS,
        harvester=lambda w: file_hash(HARVESTER),
        device=DESIGN["device"],
        design=DESIGN,
        solver=solver(),
    script:
        "../scripts/design_device.py"


rule design_figures:
    """Every design figure from the tables (no simulation)."""
    resources: **RESOURCES["design_figures"]
    group: "summary"
    input:
        **DESIGN_TABLES,
    output:
        **{f: report(f"results/figures/{f}.png", caption=f"../report/{f}.rst",
                     category="Beyond the paper") for f in DESIGN_FIGURES},
        pdf=expand("results/figures/{f}.pdf", f=DESIGN_FIGURES),
    log:
        f"{LOGS}/design/figures.log",
    params:
        code=PLOTTING + code_hash("presentation.design_plots"),
        design=DESIGN,
        base=baseline(),
    script:
        "../scripts/design_figures.py"


rule design_section:
    """The report's "Beyond the paper" section (HTML fragment, figures embedded)."""
    resources: **RESOURCES["design_section"]
    group: "summary"
    input:
        **DESIGN_TABLES,
        figures=expand("results/figures/{f}.png", f=DESIGN_FIGURES),
    output:
        DESIGN_SECTION,
    log:
        f"{LOGS}/design/section.log",
    params:
        code=code_hash("presentation.design_report", "tables"),
        design=DESIGN,
        base=baseline(),
        captions=CAPTIONS,
    script:
        "../scripts/design_section.py"


rule design:
    """`snakemake design`: every design table, figure and the report section."""
    input:
        expand("results/figures/{f}.{ext}", f=DESIGN_FIGURES, ext=["png", "pdf"]),
        DESIGN_SECTION,
