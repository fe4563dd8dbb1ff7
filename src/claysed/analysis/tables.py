"""Units and long names of every column of the aggregate tables.

Quantities that :mod:`claysed.quantities` already names take their attributes from there;
the analysis-only columns are listed here (SI units, CF/UDUNITS spelling).
"""

from __future__ import annotations

from claysed import quantities

# column -> (units, long_name); columns found in claysed.quantities are not repeated here
COLUMNS: dict[str, tuple[str, str]] = {
    "run": ("1", "run identifier (trajectory file stem)"),
    "seed": ("1", "random seed of the initial configuration"),
    "method": ("1", "integration method of the engine"),
    "frame": ("1", "frame index in the trajectory"),
    "aggregate_label": ("1", "aggregate label within the frame (gap rule or engine aggregate_id)"),
    "aggregate_source": ("1", "where aggregates come from: gap rule or the engine's aggregate_id"),
    "aggregate_definition": ("1", "the aggregate definition in words (gap rule, well rule or engine)"),
    "num_particles": ("1", "number of member particles"),
    "solid_mass": ("kg", "solid mass, discs taken as spheres of the particle radius"),
    "centroid_x": ("m", "mass-weighted centroid, horizontal"),
    "centroid_y": ("m", "mass-weighted centroid, height above the floor"),
    "lowest_height": ("m", "height of the aggregate's lowest point above the floor"),
    "circle_x": ("m", "centre of the minimal enclosing circle, horizontal"),
    "circle_y": ("m", "centre of the minimal enclosing circle, height"),
    "radius_of_gyration": ("m", "radius of gyration of the member discs (2-D, area-weighted)"),
    "spans_box": ("1", "aggregate wraps all the way round the periodic box (size undefined)"),
    "solid_fraction_area2d": ("1", "solid area fraction in the enclosing circle"),
    "solid_fraction_sphere3d": ("1", "solid volume fraction in the enclosing sphere"),
    "solid_fraction_gyration": ("1", "solid area fraction in the disc of equal radius of gyration"),
    "aggregate_density_area2d": ("kg m-3", "aggregate bulk density, 2-D area fraction"),
    "aggregate_density_sphere3d": ("kg m-3", "aggregate bulk density, 3-D sphere"),
    "aggregate_density_gyration": ("kg m-3", "aggregate bulk density, radius-of-gyration disc"),
    "density_definition": ("1", "definition used for aggregate_density"),
    "parent_label": ("1", "label in the previous frame holding most of the members' mass"),
    "parent_mass_fraction": ("1", "share of the members' mass carried by parent_label"),
    "num_aggregates": ("1", "number of aggregates in the frame"),
    "num_aggregated_particles": ("1", "number of particles belonging to an aggregate"),
    "fraction_aggregated": ("1", "fraction of all particles belonging to an aggregate"),
    "mean_aggregate_size": ("m", "mean aggregate diameter in the frame"),
    "max_aggregate_size": ("m", "largest aggregate diameter in the frame"),
}


def column_attrs(name: str) -> dict[str, str]:
    """``{"units", "long_name"}`` of a table column."""
    if name in quantities.QUANTITIES:
        return quantities.attrs(name)
    if name in COLUMNS:
        units, long = COLUMNS[name]
        return {"units": units, "long_name": long}
    raise KeyError(f"column {name!r} has no units entry in claysed.analysis.tables.COLUMNS")
