# claysed study workflow.  Run:  snakemake --cores 2  then  snakemake --report results/report.html
# (or both at once: snakemake --cores 2 --report-after-run --report results/report.html).
from snakemake.utils import min_version

min_version("9.0")


configfile: "config/config.yaml"


report: "workflow/report/workflow.rst"


include: "workflow/rules/common.smk"
include: "workflow/rules/study_common.smk"
include: "workflow/rules/forces.smk"
include: "workflow/rules/stability.smk"
include: "workflow/rules/simulate.smk"
include: "workflow/rules/analyse.smk"
include: "workflow/rules/figures.smk"
include: "workflow/rules/reproduction.smk"
include: "workflow/rules/movies.smk"
include: "workflow/rules/definitions.smk"
include: "workflow/rules/sensitivity.smk"
include: "workflow/rules/presets.smk"


localrules:
    all,


rule all:
    input:
        f"{RESULTS}/figures/figure4_paper.png",
        f"{RESULTS}/figures/figure4_study_curves.png",
        f"{RESULTS}/figures/figure4_study_barriers.png",
        f"{RESULTS}/forces/born_penetration.csv",
        f"{RESULTS}/forces/critical_potentials.csv",
        # the stability map and the CCC (issue 16)
        STABILITY_OUTPUTS,
        f"{RESULTS}/figures/figure5.png",
        f"{RESULTS}/figures/figure6.png",
        f"{RESULTS}/figures/figure7.png",
        f"{RESULTS}/figures/max_density.png",
        f"{RESULTS}/tables/comparison.csv",
        f"{RESULTS}/tables/summary.csv",
        f"{RESULTS}/tables/max_density.csv",
        # the claim-by-claim reproduction table (issue 7), for the study and for each preset
        f"{RESULTS}/tables/reproduction.csv",
        # one movie per condition, the first seed's run (issue 18)
        expand(f"{RESULTS}/movies/{{point}}/movie.mp4", point=POINTS),
        # contacts, time series, other aggregate definitions, sensitivity (issue 17)
        DEFINITION_OUTPUTS,
        SENSITIVITY_OUTPUTS,
