"""Resting penetration of the Born wall against van der Waals, for the stiffness choice."""

import logging

from claysed import forcecurves
from claysed.analysis.io import write_table_page

logging.basicConfig(filename=snakemake.log[0], level=logging.INFO, format="%(message)s")
study = snakemake.params.study
check = study["born_check"]
table = forcecurves.born_penetration(check["diameter"], check["born_stiffness"],
                                     check["hamaker_constant"], born_gap=study["born_gap"])
logging.info("Born penetration:\n%s", table.to_string())
forcecurves.write_table(table, snakemake.output.table)
write_table_page(table, snakemake.output.table_page, "Born wall: resting penetration against van der Waals",
                 "born_penetration.csv")
