# mdtm outside the box where it is exact (gamma != 0) checks itself against a taylor run
FIG2_FAMILIES = {"rk": ["rk"], "mdtm": ["mdtm"] + (["taylor"] if config["fig2"]["gamma"] else [])}


rule fig2_pluck:
    """Fig. 2: single pluck with w_d = 0.6, gamma = 0.01 by one method (rk or mdtm)."""
    resources: **RESOURCES["fig2_pluck"]
    group: "simulations"
    input:
        lambda w: warm(*FIG2_FAMILIES[w.method]),
    output:
        "results/tables/fig2/{method}.parquet",
        contact="results/tables/fig2/contact/{method}.parquet",
    log:
        f"{LOGS}/fig2_pluck_{{method}}.log",
    benchmark:
        "results/benchmarks/fig2_pluck/{method}.tsv"
    params:
        code=NUMERICS,
        base=lambda w: baseline(w_d=config["fig2"]["w_d"], gamma=config["fig2"]["gamma"]),
        speed=config["fig2"]["speed"],
        t_end=config["fig2"]["t_end"],
        n_samples=config["single"]["n_samples"],
        vary=config["single"]["vary"],
        solver=solver(),
    wildcard_constraints:
        method="rk|mdtm",
    script:
        "../scripts/single_pluck.py"


rule pluck_point:
    """One pluck of a sweep's named points S{i} (fig3: the speeds, fig5: the overlaps)."""
    resources: **RESOURCES["pluck_point"]
    group: "simulations"
    input:
        warm("rk"),
    output:
        "results/tables/{fig}/S{i}.parquet",
        contact="results/tables/{fig}/contact/S{i}.parquet",
    log:
        f"{LOGS}/pluck_point_{{fig}}_S{{i}}.log",
    benchmark:
        "results/benchmarks/pluck_point/{fig}_S{i}.tsv"
    params:
        code=NUMERICS,
        base=lambda w: point_scenario(w.fig, w.i)[0],
        speed=lambda w: point_scenario(w.fig, w.i)[1],
        t_end=config["single"]["t_end"],
        n_samples=config["single"]["n_samples"],
        vary=config["single"]["vary"],
        solver=solver(),
        method="rk",
    wildcard_constraints:
        fig="|".join(SWEEP_FIGURES),
        i=r"\d+",
    script:
        "../scripts/single_pluck.py"


rule sweep:
    """Figs. 3b-c (plucking speed) and 5b-c (overlap length): one row per pluck."""
    resources: **RESOURCES["sweep"]
    input:
        warm("rk"),
    output:
        "results/tables/{fig}/sweep.csv",
    log:
        f"{LOGS}/sweep_{{fig}}.log",
    benchmark:
        "results/benchmarks/sweep/{fig}.tsv"
    params:
        code=NUMERICS,
        base=baseline(),
        axis=lambda w: config[w.fig]["axis"],
        grid=lambda w: config[w.fig]["sweep"],
        t_end=config["single"]["t_end"],
        vary=config["single"]["vary"],
        solver=solver(),
    wildcard_constraints:
        fig="|".join(SWEEP_FIGURES),
    group:
        "sweeps"
    script:
        "../scripts/sweep.py"
