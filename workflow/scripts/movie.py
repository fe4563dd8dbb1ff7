"""The movie of one run (claysed.movie)."""

import logging
import sys

from claysed.movie import render_movie

sys.stderr = open(snakemake.log[0], "w", buffering=1)  # tracebacks go to the log too
logging.basicConfig(stream=sys.stderr, level=logging.INFO, format="%(message)s")
path = render_movie(snakemake.input[0], snakemake.output[0])
logging.info("seed %s: wrote %s from %s", snakemake.params.seed, path, snakemake.input[0])
