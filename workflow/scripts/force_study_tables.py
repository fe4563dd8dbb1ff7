"""Net force curves, barrier heights and critical potentials on the study grid."""

import logging

from claysed import forcecurves
from claysed.analysis.io import write_table_page

logging.basicConfig(filename=snakemake.log[0], level=logging.INFO, format="%(message)s")
study = snakemake.params.study
grid = study["grid"]
gaps = forcecurves.gap_grid(study["gap_min"], study["gap_max"], study["num_gaps"], "log")
axes = (grid["ionic_strength"], grid["surface_potential"], grid["diameter"],
        grid["hamaker_constant"], gaps)
model = dict(double_layer_model=study["double_layer_model"], born_gap=study["born_gap"],
             van_der_waals_model=study["van_der_waals_model"])
curves = forcecurves.study_curves(*axes, born_stiffness=study["born_stiffness"], **model)
summary = forcecurves.study_summary(*axes, **model)
critical = forcecurves.critical_potentials(grid["critical_ionic_strength"], grid["diameter"],
                                           grid["hamaker_constant"], gaps, **model)
logging.info("barriers:\n%s\ncritical potentials:\n%s", summary.to_string(), critical.to_string())
forcecurves.write_table(curves, snakemake.output.curves)
forcecurves.write_table(summary, snakemake.output.summary)
forcecurves.write_table(critical, snakemake.output.critical)
write_table_page(summary, snakemake.output.summary_page, "Force barriers on the study grid",
                 "study_barriers.csv")
write_table_page(critical, snakemake.output.critical_page, "Critical surface potentials",
                 "critical_potentials.csv")
