def sweep_points(fig):
    n = len(config[fig]["speeds" if fig == "fig3" else "overlaps"])
    return [f"results/tables/{fig}/S{i}_contact.parquet" for i in range(1, n + 1)]


def grid_points(fig, src):
    return [f"results/tables/{src}/S{i + 1}.parquet" for i in config[fig]["points"]]


FIGURE_INPUTS = {
    "fig2": {"rk": "results/tables/fig2/rk.parquet",
             "mdtm": "results/tables/fig2/mdtm.parquet",
             "rk_contact": "results/tables/fig2/rk_contact.parquet",
             "mdtm_contact": "results/tables/fig2/mdtm_contact.parquet"},
    "fig3": {"points": sweep_points("fig3"), "sweep": "results/tables/fig3/sweep.csv"},
    "fig4": {"points": grid_points("fig4", "fig3")},
    "fig5": {"points": sweep_points("fig5"), "sweep": "results/tables/fig5/sweep.csv"},
    "fig6": {"points": grid_points("fig6", "fig5")},
    "fig7": {"series": expand("results/tables/periodic/{c}.parquet", c=["a", "b"]),
             "revolutions": expand("results/tables/periodic/{c}_revolutions.csv",
                                   c=["a", "b"])},
    "fig8": {"series": ["results/tables/periodic/fig8.parquet"],
             "revolutions": ["results/tables/periodic/fig8_revolutions.csv"]},
}

for _fig in FIGURES:

    rule:
        name:
            f"plot_{_fig}"
        input:
            **FIGURE_INPUTS[_fig],
        output:
            png=report(f"results/figures/{_fig}.png", caption=f"../report/{_fig}.rst",
                       category="Figures"),
            pdf=f"results/figures/{_fig}.pdf",
        params:
            figure=_fig,
            points=lambda w, f=_fig: config[f].get("points") if f in ("fig4", "fig6") else None,
        script:
            "../scripts/plot.py"
