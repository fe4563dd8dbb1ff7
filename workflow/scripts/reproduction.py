"""The reproduction table of one study or preset, and its discussion page (issue 7)."""

import json
import logging
import sys
from pathlib import Path

import pandas as pd

from claysed.analysis import read_trajectory
from claysed.analysis.experimental import load_experimental
from claysed.analysis.io import write_table_page, write_text_atomic
from claysed.analysis.reproduction import (Tolerances, barrier_table, dataset_metrics,
                                           render_discussion, reproduction_table, rst_to_html,
                                           seed_spread, time_scales)

sys.stderr = open(snakemake.log[0], "w", buffering=1)  # tracebacks go to the log too
logging.basicConfig(stream=sys.stderr, level=logging.INFO, format="%(message)s")
p, out = snakemake.params, snakemake.output
options = dict(min_particles=p.min_particles, gap_threshold=p.gap_threshold,
               density_definition=p.density_definition, top_fraction=p.top_fraction,
               well_depth_kT=p.well_depth_kT)
metrics, heights = [], []
for path, run in zip(snakemake.input.trajectories, p.runs):
    ds = read_trajectory(path)
    heights.append(float(ds.attrs["box_height"]))
    metrics.append(dataset_metrics(ds, run, **options))
metrics = pd.concat(metrics, ignore_index=True)
tolerances = Tolerances(**p.tolerances)
claims = load_experimental(p.experimental_directory).claims
table = reproduction_table(metrics, claims, p.ionic_sweep, p.potential_sweep, tolerances, p.preset)
barriers = barrier_table(p.physics, p.conditions)
info = {"preset": p.preset, "note": p.note, "duration": p.duration,
        "min_particles": p.min_particles, "tolerances": p.tolerances,
        "time_scales": time_scales(p.physics, p.duration, max(heights))}
write_text_atomic(out.metrics, metrics.to_csv(index=False))
write_text_atomic(out.spread, seed_spread(metrics).to_csv(index=False))
write_text_atomic(out.table, table.to_csv(index=False))
write_table_page(table, out.table_page, f"Reproduction table: {p.preset}", "reproduction.csv")
write_text_atomic(out.barriers, barriers.to_csv(index=False))
write_text_atomic(out.info, json.dumps(info, indent=2) + "\n")
rst = render_discussion(Path(snakemake.input.template).read_text(), [
    {"name": p.preset, "note": p.note, "table": table, "metrics": metrics,
     "barriers": barriers, "info": info}])
write_text_atomic(out.rst, rst)
write_text_atomic(out.html, rst_to_html(rst))
logging.info("%s: %d runs, %d claim rows; verdicts %s", p.preset, len(p.runs), len(table),
             table["verdict"].value_counts().to_dict())
