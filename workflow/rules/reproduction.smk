# The reproduction table (issue 7): each claim of the paper against ours, with verdicts
# computed from the tolerances in config `reproduction:`, and its discussion page; part
# of `all` for the study and for each preset (config/presets/*.yaml).
# `reproduction_presets` gathers every table made so far.


localrules:
    reproduction,
    reproduction_presets,


rule reproduction:
    input:
        trajectories=expand("{run}/trajectory.nc", run=RUNS),
        experimental=EXPERIMENTAL_FILES,
        template=workflow.source_path("../report/reproduction.rst"),
    output:
        table=f"{RESULTS}/tables/reproduction.csv",
        table_page=report(
            f"{RESULTS}/tables/reproduction_table.html",
            caption="../report/reproduction_table.rst",
            category="Reproduction",
            labels={"item": "Reproduction table"},
        ),
        html=report(
            f"{RESULTS}/tables/reproduction.html",
            caption="../report/reproduction_page.rst",
            category="Reproduction",
            labels={"item": "Reproduction: discussion"},
        ),
        rst=f"{RESULTS}/tables/reproduction.rst",
        metrics=f"{RESULTS}/tables/reproduction_runs.csv",
        spread=f"{RESULTS}/tables/reproduction_spread.csv",
        barriers=f"{RESULTS}/tables/reproduction_barriers.csv",
        info=f"{RESULTS}/tables/reproduction.json",
    log:
        f"{RESULTS}/logs/reproduction.log",
    benchmark:
        f"{RESULTS}/benchmarks/reproduction.tsv"
    conda:
        "../envs/claysed.yaml"
    params:
        preset=PRESET if PRESET is not None else "study",
        note=config["preset_note"],
        runs=[run.removeprefix(f"{RESULTS}/runs/") for run in RUNS],
        min_particles=REPRODUCTION_MIN_PARTICLES,
        gap_threshold=ANALYSIS["gap_threshold"],
        well_depth_kT=ANALYSIS["well_depth_kT"],
        density_definition=ANALYSIS["density_definition"],
        top_fraction=REPRODUCTION["top_fraction"],
        tolerances=_sorted_plain(REPRODUCTION_TOLERANCES),
        ionic_sweep=_sorted_plain(SWEEPS["ionic_strength"]),
        potential_sweep=_sorted_plain(SWEEPS["surface_potential"]),
        conditions=[list(pair) for pair in _grid(SWEEPS)],
        physics=_sorted_plain(RUN_CONFIGS[(POINTS[0], SEEDS[0])]["physics"]),
        duration=RUN_CONFIGS[(POINTS[0], SEEDS[0])]["numerics"]["duration"],
        experimental_directory=experimental_directory,
    script:
        "../scripts/reproduction.py"


rule reproduction_presets:
    input:
        tables=REPRODUCTION_TABLES,
        template=workflow.source_path("../report/reproduction.rst"),
    output:
        table="results/reproduction/presets.csv",
        table_page=report(
            "results/reproduction/presets_table.html",
            caption="../report/reproduction_table.rst",
            category="Reproduction",
            labels={"item": "Reproduction table of every preset"},
        ),
        html=report(
            "results/reproduction/presets.html",
            caption="../report/reproduction_page.rst",
            category="Reproduction",
            labels={"item": "Reproduction across presets: discussion"},
        ),
        rst="results/reproduction/presets.rst",
    log:
        "results/logs/reproduction_presets.log",
    conda:
        "../envs/claysed.yaml"
    script:
        "../scripts/reproduction_presets.py"
