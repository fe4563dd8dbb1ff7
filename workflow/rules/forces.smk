# The force laws and the Figure 4 study (issue 3): tables in <RESULTS>/forces/, figures in
# <RESULTS>/figures/figure4*.png (RESULTS: common.smk).  Each rule gets only the keys of
# force_study its script reads (parts of the sorted plain FORCE_STUDY of common.smk), so
# that changing one key reruns only the jobs that depend on it.
FORCE_FIGURE4 = {
    k: FORCE_STUDY[k]
    for k in ("figure4", "born_gap", "born_stiffness", "van_der_waals_model")
}
FORCE_GRID = {
    k: FORCE_STUDY[k]
    for k in (
        "grid",
        "gap_min",
        "gap_max",
        "num_gaps",
        "double_layer_model",
        "van_der_waals_model",
        "born_gap",
        "born_stiffness",
    )
}
FORCE_BORN_CHECK = {k: FORCE_STUDY[k] for k in ("born_check", "born_gap")}


localrules:
    force_figure4_table,
    force_study_tables,
    force_born_check,
    figure4_paper,
    figure4_study,


rule force_figure4_table:
    output:
        table=f"{RESULTS}/forces/figure4_curves.csv",
        shape=f"{RESULTS}/forces/figure4_shape.csv",
        table_page=report(
            f"{RESULTS}/forces/figure4_curves.html",
            caption="../report/figure4_curves.rst",
            category="Force laws",
            labels={"item": "Figure 4 force components"},
        ),
    log:
        f"{RESULTS}/logs/forces/figure4_table.log",
    benchmark:
        f"{RESULTS}/benchmarks/forces/force_figure4_table.tsv"
    conda:
        "../envs/claysed.yaml"
    params:
        study=FORCE_FIGURE4,
    script:
        "../scripts/force_figure4_table.py"


rule force_study_tables:
    output:
        curves=f"{RESULTS}/forces/study_curves.csv",
        summary=f"{RESULTS}/forces/study_barriers.csv",
        critical=f"{RESULTS}/forces/critical_potentials.csv",
        summary_page=report(
            f"{RESULTS}/forces/study_barriers.html",
            caption="../report/study_barriers.rst",
            category="Force laws",
            labels={"item": "Force barriers on the study grid"},
        ),
        critical_page=report(
            f"{RESULTS}/forces/critical_potentials.html",
            caption="../report/critical_potentials.rst",
            category="Force laws",
            labels={"item": "Critical surface potentials"},
        ),
    log:
        f"{RESULTS}/logs/forces/study_tables.log",
    benchmark:
        f"{RESULTS}/benchmarks/forces/force_study_tables.tsv"
    conda:
        "../envs/claysed.yaml"
    params:
        study=FORCE_GRID,
    script:
        "../scripts/force_study_tables.py"


rule force_born_check:
    output:
        table=f"{RESULTS}/forces/born_penetration.csv",
        table_page=report(
            f"{RESULTS}/forces/born_penetration.html",
            caption="../report/born_penetration.rst",
            category="Force laws",
            labels={"item": "Born wall penetration check"},
        ),
    log:
        f"{RESULTS}/logs/forces/born_check.log",
    benchmark:
        f"{RESULTS}/benchmarks/forces/force_born_check.tsv"
    conda:
        "../envs/claysed.yaml"
    params:
        study=FORCE_BORN_CHECK,
    script:
        "../scripts/force_born_check.py"


rule figure4_paper:
    input:
        table=f"{RESULTS}/forces/figure4_curves.csv",
        shape=f"{RESULTS}/forces/figure4_shape.csv",
    output:
        report(
            f"{RESULTS}/figures/figure4_paper.png",
            caption="../report/figure4_paper.rst",
            category="Force laws",
            labels={"item": "Figure 4 with the paper's parameters"},
        ),
    log:
        f"{RESULTS}/logs/figures/figure4_paper.log",
    benchmark:
        f"{RESULTS}/benchmarks/forces/figure4_paper.tsv"
    conda:
        "../envs/claysed.yaml"
    params:
        dpi=FIGURES["dpi"],
    script:
        "../scripts/figure4_paper.py"


rule figure4_study:
    input:
        curves=f"{RESULTS}/forces/study_curves.csv",
        summary=f"{RESULTS}/forces/study_barriers.csv",
    output:
        curves=report(
            f"{RESULTS}/figures/figure4_study_curves.png",
            caption="../report/figure4_study_curves.rst",
            category="Force laws",
            labels={"item": "Net force curves on the study grid"},
        ),
        barriers=report(
            f"{RESULTS}/figures/figure4_study_barriers.png",
            caption="../report/figure4_study_barriers.rst",
            category="Force laws",
            labels={"item": "Force barriers against weight"},
        ),
    log:
        f"{RESULTS}/logs/figures/figure4_study.log",
    benchmark:
        f"{RESULTS}/benchmarks/forces/figure4_study.tsv"
    conda:
        "../envs/claysed.yaml"
    params:
        dpi=FIGURES["dpi"],
    script:
        "../scripts/figure4_study.py"
