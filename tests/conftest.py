"""Set-up shared by every test module.

``make test`` runs the suite in two pytest-xdist worker processes (``-n 2``, whole files
per worker: the modules' fixtures are built once).  Numba's on-disk cache is not safe for
two processes compiling new signatures of one function at the same moment (each rewrites
the function's index from what it read, so one entry can name the other's data file), so
each worker keeps its own cache under ``.numba-cache/<worker>``.  This must run before
numba is imported, which conftest.py does: pytest loads it before any test module.  A
serial ``pytest`` keeps Numba's default cache beside the sources.
"""

from __future__ import annotations

import os
from pathlib import Path

_WORKER = os.environ.get("PYTEST_XDIST_WORKER")
if _WORKER and "NUMBA_CACHE_DIR" not in os.environ:
    os.environ["NUMBA_CACHE_DIR"] = str(Path(__file__).resolve().parents[1] / ".numba-cache" / _WORKER)
