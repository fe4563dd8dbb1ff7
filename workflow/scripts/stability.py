"""Stability map, CCC against potential and the potential for a target CCC (one rule)."""

import logging

from claysed.analysis import stability
from claysed.analysis.io import write_table_page, write_text_atomic
from claysed.figures import stability as figures
from claysed.figures.style import save

logging.basicConfig(filename=snakemake.log[0], level=logging.INFO, format="%(message)s")
p, out = snakemake.params, snakemake.output
physics = stability.physics_of(p.physics, p.interaction_cutoff)
pairs = [tuple(pair) for pair in p.stability["radius_pairs"]]
tables = {
    "map": stability.stability_map(physics, p.ionic_strengths, p.surface_potentials, pairs),
    "ccc": stability.ccc_table(physics, p.stability["ccc_potentials"], pairs),
    "potential": stability.potential_table(physics, p.hamaker_constants, pairs, p.stability["target_ccc"]),
}
titles = {
    "map": "Fuchs stability ratio W (log10), without and with the Honig factor",
    "ccc": "Critical coagulation concentration against potential, model and closed form",
    "potential": f"Potential putting the model's CCC at {p.stability['target_ccc']:g} mol/L",
}
for name, table in tables.items():
    logging.info("%s:\n%s", name, table.to_string())
    write_text_atomic(out[name], table.to_csv(index=False, float_format="%.10g"))
    write_table_page(table, out[f"{name}_page"], titles[name], f"stability_{name}.csv")
save(figures.map_figure(tables["map"]), out.map_figure, dpi=p.dpi)
save(figures.ccc_figure(tables["ccc"], tables["potential"], p.stability["target_ccc"]), out.ccc_figure, dpi=p.dpi)
