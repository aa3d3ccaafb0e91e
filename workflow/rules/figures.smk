for _fig in FIGURES:

    rule:
        name:
            f"plot_{_fig}"
        resources: **RESOURCES["plot"]
        group: "summary"
        input:
            **FIGURE_INPUTS[_fig],
        output:
            png=report(f"results/figures/{_fig}.png", caption=f"../report/{_fig}.rst",
                       category="Figures"),
            pdf=f"results/figures/{_fig}.pdf",
        log:
            f"{LOGS}/plot_{_fig}.log",
        benchmark:
            f"results/benchmarks/plot/{_fig}.tsv"
        params:
            code=PLOTTING,
            figure=_fig,
            points=lambda w, f=_fig: config[f].get("points") if f in ("fig4", "fig6") else None,
        script:
            "../scripts/plot.py"
