# The stability map (issue 16): Fuchs stability ratio W with and without the Honig factor on
# the force-study grid, the CCC against potential beside the closed form, and the potential
# that puts the CCC at stability.target_ccc, all from the simulation's own force laws
# (claysed.analysis.stability; docs/physics.md "Stability ratio and CCC").
# the force laws of the runs (any grid point's validated config, less the grid's own values)
STABILITY_RUN_CONFIG = RUN_CONFIGS[(POINTS[0], SEEDS[0])]
STABILITY_PHYSICS = {
    k: v
    for k, v in STABILITY_RUN_CONFIG["physics"].items()
    if k not in ("ionic_strength", "surface_potential")
}
STABILITY_HAMAKER = sorted(
    {float(STABILITY_PHYSICS["hamaker_constant"])}
    | {float(a) for a in config["stability"]["hamaker_constants"]}
)
STABILITY_OUTPUTS = [
    f"{RESULTS}/tables/stability_{name}{ext}"
    for name in ("map", "ccc", "potential")
    for ext in (".csv", ".html")
] + [f"{RESULTS}/figures/stability_map.png", f"{RESULTS}/figures/ccc.png"]


localrules:
    stability,


rule stability:
    output:
        map=f"{RESULTS}/tables/stability_map.csv",
        ccc=f"{RESULTS}/tables/stability_ccc.csv",
        potential=f"{RESULTS}/tables/stability_potential.csv",
        map_page=report(
            f"{RESULTS}/tables/stability_map.html",
            caption="../report/stability_table.rst",
            category="Force laws",
            labels={"item": "Stability ratio table"},
        ),
        ccc_page=report(
            f"{RESULTS}/tables/stability_ccc.html",
            caption="../report/stability_table.rst",
            category="Force laws",
            labels={"item": "CCC table"},
        ),
        potential_page=report(
            f"{RESULTS}/tables/stability_potential.html",
            caption="../report/stability_table.rst",
            category="Force laws",
            labels={"item": "Potential for the kaolinite CCC"},
        ),
        map_figure=report(
            f"{RESULTS}/figures/stability_map.png",
            caption="../report/stability_map.rst",
            category="Force laws",
            labels={"item": "Stability map"},
        ),
        ccc_figure=report(
            f"{RESULTS}/figures/ccc.png",
            caption="../report/ccc.rst",
            category="Force laws",
            labels={"item": "CCC against potential"},
        ),
    log:
        f"{RESULTS}/logs/forces/stability.log",
    benchmark:
        f"{RESULTS}/benchmarks/forces/stability.tsv"
    conda:
        "../envs/claysed.yaml"
    params:
        physics=STABILITY_PHYSICS,
        interaction_cutoff=STABILITY_RUN_CONFIG["numerics"]["interaction_cutoff"],
        stability=_sorted_plain(config["stability"]),
        ionic_strengths=FORCE_STUDY["grid"]["ionic_strength"],
        surface_potentials=FORCE_STUDY["grid"]["surface_potential"],
        hamaker_constants=STABILITY_HAMAKER,
        dpi=FIGURES["dpi"],
    script:
        "../scripts/stability.py"
