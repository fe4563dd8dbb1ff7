"""Figure 7 style: aggregate density against size by surface potential, pooled over seeds.

The same panels as :mod:`claysed.figures.fig6` (points, binned mean ± s.d., fitted fractal
power law with ``D_f`` in the legend), coloured by surface potential.
"""

from __future__ import annotations

import pandas as pd

from claysed.figures.fig6 import density_size_figure


def figure7(aggregates: pd.DataFrame, timeseries: pd.DataFrame | None = None,
            experimental=None, frame: str = "last", notes=None):
    """Figure 7 style: density against size by surface potential."""
    return density_size_figure(aggregates, "surface_potential", timeseries, experimental, frame,
                               notes=notes)
