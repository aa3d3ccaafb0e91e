# plectrum: replication of Sensors 2023, 23(13), 5978. `snakemake` builds every figure;
# `snakemake fig3` one of them. Parameters live in config/config.yaml, the figure registry in
# config/figures.yaml.
from snakemake.utils import min_version

min_version("9.0")


configfile: "config/config.yaml"
configfile: f"{workflow.basedir}/config/figures.yaml"


include: "workflow/rules/common.smk"
include: "workflow/rules/resources.smk"
include: "workflow/rules/warmup.smk"
include: "workflow/rules/single_pluck.smk"
include: "workflow/rules/periodic.smk"
include: "workflow/rules/accuracy.smk"
include: "workflow/rules/physical.smk"
include: "workflow/rules/design.smk"
include: "workflow/rules/circuits.smk"
include: "workflow/rules/modes.smk"
include: "workflow/rules/report.smk"
include: "workflow/rules/figures.smk"


rule all:
    default_target: True
    input:
        expand("results/figures/{fig}.{ext}", fig=FIGURES, ext=["png", "pdf"]),
        PARAMETER_TABLES,
        REPORT_PAGE,
        rules.design.input,
        rules.circuits.input,
        rules.modes.input,


for _fig in FIGURES:

    rule:
        name:
            _fig
        input:
            expand("results/figures/{fig}.{ext}", fig=[_fig], ext=["png", "pdf"]),


onsuccess:
    # a run that (re)built the report says where it is (relative to --directory)
    if os.path.exists(REPORT_PAGE) and os.path.getmtime(REPORT_PAGE) >= RUN_STARTED:
        print(f"plectrum: the report is at {os.path.abspath(REPORT_PAGE)}")
