"""Tables behind Figure 4: components and net force vs gap, and where the net is attractive."""

import logging

import pandas as pd

from claysed import forcecurves
from claysed.analysis.io import write_table_page

logging.basicConfig(filename=snakemake.log[0], level=logging.INFO, format="%(message)s")
study = snakemake.params.study
fig4 = study["figure4"]
gaps = forcecurves.gap_grid(fig4["gap_min"], fig4["gap_max"], fig4["num_gaps"], "linear")
common = dict(diameter=fig4["diameter"], hamaker_constant=fig4["hamaker_constant"], gaps=gaps,
              born_gap=study["born_gap"], born_stiffness=study["born_stiffness"],
              van_der_waals_model=study["van_der_waals_model"])
cases = [("paper", fig4["debye_length"], fig4["surface_potential"])]
if fig4.get("described_shape"):
    shape = fig4["described_shape"]
    cases.append(("described shape", shape["debye_length"], shape["surface_potential"]))
table = pd.concat([forcecurves.figure4_table(debye_length=lam, surface_potential=psi, case=case,
                                             **common) for case, lam, psi in cases],
                  ignore_index=True)
shape = forcecurves.figure4_shape(table, born_gap=study["born_gap"])
logging.info("Figure 4 net-force sign intervals:\n%s", shape.to_string())
forcecurves.write_table(table, snakemake.output.table)
forcecurves.write_table(shape, snakemake.output.shape)
write_table_page(table, snakemake.output.table_page, "Figure 4: force components against gap",
                 "figure4_curves.csv")
