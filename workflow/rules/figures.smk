# One plot rule per entry of the figure registry (config/figures.yaml): it reads only tables,
# writes PNG + PDF and the caption, generated from its template workflow/report/<fig>.rst
# and the parameters the tables recorded (so an override never leaves a caption false).
for _fig in FIGURES:

    rule:
        name:
            f"plot_{_fig}"
        resources: **RESOURCES["plot"]
        group: "summary"
        input:
            **FIGURE_INPUTS[_fig],
        output:
            png=report(f"results/figures/{_fig}.png",
                       caption=os.path.abspath(f"results/figures/{_fig}.rst"),
                       category="Figures"),
            pdf=f"results/figures/{_fig}.pdf",
            caption=f"results/figures/{_fig}.rst",
        log:
            f"{LOGS}/plot_{_fig}.log",
        benchmark:
            f"results/benchmarks/plot/{_fig}.tsv"
        params:
            code=PLOTTING,
            figure=_fig,
            plot=config["figures"][_fig]["plot"],
            options=config["figures"][_fig].get("options", {}),
            template=f"{CAPTIONS}/{_fig}.rst",
            template_hash=file_hash(f"{CAPTIONS}/{_fig}.rst"),
        script:
            "../scripts/plot.py"
