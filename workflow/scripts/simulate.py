"""One simulation run: the run config from params, a resumable checkpoint next to the output."""

import logging
import sys
from pathlib import Path

from claysed.engine import load_config, simulate
from claysed.engine.run import config_digest

sys.stderr = open(snakemake.log[0], "w", buffering=1)  # tracebacks go to the log too
logging.basicConfig(stream=sys.stderr, level=logging.INFO, format="%(asctime)s %(message)s")
config = load_config(snakemake.params.run)
output = Path(snakemake.output[0])
# The checkpoint's name carries the config digest: a killed job resumes from its own
# checkpoint, and one left by a different config is removed rather than refused.
checkpoint = output.with_name(f"{output.stem}.checkpoint-{config_digest(config)[:16]}.npz")
for stale in output.parent.glob(f"{output.stem}.checkpoint-*.npz"):
    if stale != checkpoint:
        logging.info("removing checkpoint of another config: %s", stale)
        stale.unlink()
logging.info("run config: %s", snakemake.params.run)
# the rule's threads (resources.simulate.threads of the config); the frames go to the file
# one by one (a partial file beside it, renamed when the run completes; a resumed job
# writes on into it)
trajectory = simulate(config, checkpoint=checkpoint, resume=True, progress=True, threads=snakemake.threads,
                      output=output)
logging.info("counters %s, wall time %.1f s; wrote %s", trajectory.counters, trajectory.wall_time, output)
