"""Every preset's reproduction table in one CSV, and the discussion across presets."""

import json
import logging
import sys
from pathlib import Path

import pandas as pd

from claysed.analysis.io import write_table_page, write_text_atomic
from claysed.analysis.reproduction import render_discussion, rst_to_html

sys.stderr = open(snakemake.log[0], "w", buffering=1)  # tracebacks go to the log too
logging.basicConfig(stream=sys.stderr, level=logging.INFO, format="%(message)s")
presets = []
for table_path in snakemake.input.tables:
    folder = Path(table_path).parent
    info = json.loads((folder / "reproduction.json").read_text())
    presets.append({"name": info["preset"], "note": info["note"], "info": info,
                    "table": pd.read_csv(table_path),
                    "metrics": pd.read_csv(folder / "reproduction_runs.csv"),
                    "barriers": pd.read_csv(folder / "reproduction_barriers.csv")})
combined = pd.concat([p["table"] for p in presets], ignore_index=True)
write_text_atomic(snakemake.output.table, combined.to_csv(index=False))
write_table_page(combined, snakemake.output.table_page, "Reproduction table of every preset", "presets.csv")
rst = render_discussion(Path(snakemake.input.template).read_text(), presets)
write_text_atomic(snakemake.output.rst, rst)
write_text_atomic(snakemake.output.html, rst_to_html(rst))
logging.info("%d presets, %d rows -> %s", len(presets), len(combined), snakemake.output.table)
