"""The reproduction table: each claim of Lu et al. (2008) against our value, with a verdict.

Three steps, each a plain function of tables so that it can be tested on hand-built data:

1. :func:`run_metrics` — per trajectory, the numbers the claims speak of, for each
   aggregate source (``gap``: the paper's 10 Å rule; ``engine``: the trajectory's
   ``aggregate_id``) and each smallest-aggregate size: the densest aggregate, the size of
   the densest size bin, the share of aggregates at 2–14 µm, the share of particles in
   aggregates, and (source-independent) the mean settling speed and the share of
   particles left in the top of the column.  Final frame against the first.
2. :func:`seed_spread` — mean, s.d. (ddof = 1), min and max over seeds per condition.
3. :func:`reproduction_table` — one row per claim (and part), with the claimed value taken
   from the claims CSV (``data/experimental/lu2008_text_claims.csv``) or, for the three
   trend statements that file does not hold, from :data:`TREND_QUOTES` (verbatim sentences,
   checked against the paper's text by the tests), our mean ± s.d. over seeds and a
   verdict computed by :func:`value_verdict` / :func:`trend_verdict` from the tolerances
   in :class:`Tolerances` (config ``reproduction:``).

Changes between two conditions (trends) are taken seed by seed: runs with the same seed
start from the same positions and diameters whatever the chemistry, so the per-seed
difference removes most of the configuration noise; its mean and s.d. over seeds are
reported.

Verdicts (:data:`VERDICTS`):

* value claims: ``|rel| <= tolerance`` reproduced, ``<= partly_tolerance`` partly, else
  not, with ``rel`` = (ours − nearest bound)/nearest bound (0 inside a range; a ``>=``
  claim has no upper bound); "not testable" when we have no value (no aggregates);
* trend claims: the mean per-seed change must have the claimed sign and exceed both
  ``min_change`` × the reference value (material) and ``trend_sigma`` × its s.d. over
  seeds (beyond the noise): reproduced; the claimed sign and material but within the
  noise (or a single seed): partly; the other sign or an immaterial change: not.  "More
  flocculation" is reproduced only if the share also reaches "almost all" (>= 0.9);
* a claim with both (a value at each end of a sweep and the trend between): reproduced
  if both ends are reproduced and the trend is; partly if the trend has the claimed sign
  or both ends are at least partly reproduced; else not.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pandas as pd

from claysed import constants, forces
from claysed.analysis.aggregates import frame_aggregates
from claysed.analysis.clusters import AGGREGATE_SOURCES, DEFAULT_GAP_THRESHOLD
from claysed.analysis.experimental import relative_difference
from claysed.analysis.statistics import binned_density, valid_aggregates
from claysed.errors import ConfigError

VERDICTS = ("reproduced", "partly", "not", "not testable")

# Statements of the paper that the claims CSV does not hold as numbers: the trend each
# asserts, the quote (verbatim, tests/test_reproduction.py checks it against the paper's
# text) and where it stands.  The CSV row ``lu2008_density_decrease_15um`` quotes the
# first sentence too.
TREND_QUOTES = {
    "flocculation_at_high_ionic_strength": (
        "SIMULATION RESULTS (paragraph on Figure 5)",
        "Finally, at high ionic strength, almost all of the particles will flocculate and "
        "settle at a much higher velocity",
    ),
    "fewer_particles_at_top": (
        "DISCUSSION",
        "Our simulation results also demonstrate that as the sizes of the aggregates and the "
        "settling velocity increase, the amount of particles at the top of the sedimentation "
        "column decreases.",
    ),
    "ionic_strength_more_than_potential": (
        "SIMULATION RESULTS > Impact of surface charge on aggregate density and size",
        "Based on these simulations, it is observed that the effect of the surface charge, "
        "however, is not as pronounced as that of the ionic strength with respect to "
        "aggregate size and density.",
    ),
}

TABLE_COLUMNS = (
    "preset", "claim", "part", "reference", "condition", "aggregate_source", "min_particles",
    "units", "claimed_low", "claimed_high", "ours_mean", "ours_sd", "ours_min", "ours_max",
    "num_seeds", "verdict", "overall", "basis",
)

METRICS = ("num_aggregates", "max_aggregate_density", "size_at_max_binned_density",
           "fraction_size_2_14um", "fraction_aggregated", "density_ratio_beyond",
           "mean_settling_velocity", "fraction_at_top")
_SOURCE_FREE = ("mean_settling_velocity", "fraction_at_top")


@dataclass(frozen=True)
class Tolerances:
    """The verdict thresholds (config ``reproduction:``; all dimensionless)."""

    tolerance: float = 0.05
    partly_tolerance: float = 0.15
    trend_sigma: float = 1.0
    min_change: float = 0.01
    asymptote_share: float = 0.5

    def __post_init__(self):
        if not 0 <= self.tolerance <= self.partly_tolerance:
            raise ConfigError(
                f"reproduction: need 0 <= tolerance <= partly_tolerance; got "
                f"{self.tolerance}, {self.partly_tolerance}")
        if self.trend_sigma < 0 or self.min_change < 0 or not 0 <= self.asymptote_share <= 1:
            raise ConfigError("reproduction: trend_sigma, min_change >= 0 and "
                              "0 <= asymptote_share <= 1")


# --------------------------------------------------------------------------------------
# 1. Per-run metrics
# --------------------------------------------------------------------------------------

def _aggregate_metrics(table: pd.DataFrame, num_particles: int, size_range, decrease_size):
    """The claim statistics of one frame's aggregate table."""
    valid = valid_aggregates(table)
    out = {
        "num_aggregates": int(len(valid)),
        "fraction_aggregated": float(table["num_particles"].sum() / num_particles)
        if len(table) else 0.0,
        "max_aggregate_density": np.nan, "size_at_max_binned_density": np.nan,
        "fraction_size_2_14um": np.nan, "density_ratio_beyond": np.nan,
    }
    if valid.empty:
        return out
    size = valid["aggregate_size"].to_numpy(float)
    out["max_aggregate_density"] = float(valid["aggregate_density"].max())
    out["fraction_size_2_14um"] = float(np.mean((size >= size_range[0]) & (size <= size_range[1])))
    binned = binned_density(valid)
    out["size_at_max_binned_density"] = float(
        binned.loc[binned["aggregate_density"].idxmax(), "aggregate_size"])
    below = binned[binned["size_high"] <= decrease_size]
    beyond = valid[valid["aggregate_size"] >= decrease_size]
    if len(beyond) and len(below):
        out["density_ratio_beyond"] = float(
            beyond["aggregate_density"].mean() / below["aggregate_density"].max())
    return out


def run_metrics(x, y, radius, time, box_width: float, periodic_x: bool,
                solid_density: float, water_density: float, run_info: dict,
                min_particles=(2,), aggregate_id=None,
                gap_threshold: float = DEFAULT_GAP_THRESHOLD,
                density_definition: str = "area2d", top_fraction: float = 0.5,
                size_range=(2e-6, 14e-6), decrease_size: float = 15e-6,
                well_ids=None) -> pd.DataFrame:
    """The claim statistics of one run, final frame (and first frame for motion).

    Parameters
    ----------
    x, y : array (T, N)
        Centres [m].  radius : array (N,) [m].  time : array (T,) [s].
    aggregate_id : array (T, N), optional
        The engine's cluster labels; without it only the gap rule is evaluated.
    well_ids : array (N,), optional
        Labels of the last frame under the well rule
        (:func:`claysed.analysis.energy.well_labels`): adds the ``energy`` source.
    min_particles : sequence of int
        Smallest aggregate sizes to evaluate.
    top_fraction : float
        The top of the column is the upper ``top_fraction`` of the initial suspension
        height ``max(y0 + r)``.
    size_range : (float, float)
        [m] the paper's 2–14 µm.  decrease_size : float, [m] the paper's ~15 µm.

    Returns
    -------
    DataFrame
        One row per (aggregate_source, min_particles): ``run_info`` columns,
        ``aggregate_source``, ``min_particles``, and :data:`METRICS`.
        ``mean_settling_velocity`` [m/s] is the number-mean over particles of
        (y(0) − y(T))/T; ``fraction_at_top`` [1] the share of particles whose centre is
        above (1 − top_fraction) of the initial height at the last frame.
        ``density_ratio_beyond`` is the mean density of aggregates at or beyond
        ``decrease_size`` over the highest binned mean density below it (NaN if either
        is empty).
    """
    x = np.atleast_2d(np.asarray(x, float))
    y = np.atleast_2d(np.asarray(y, float))
    radius = np.asarray(radius, float)
    time = np.atleast_1d(np.asarray(time, float))
    if x.shape != y.shape or x.shape[0] != time.size or x.shape[1] != radius.size:
        raise ConfigError(f"x, y must be (time, particle) = ({time.size}, {radius.size}); "
                          f"got {x.shape}, {y.shape}")
    if not 0 < top_fraction <= 1:
        raise ConfigError(f"top_fraction must be in (0, 1]; got {top_fraction}")
    duration = float(time[-1] - time[0])
    height0 = float(np.max(y[0] + radius))
    motion = {
        "mean_settling_velocity": float(np.mean(y[0] - y[-1]) / duration) if duration > 0
        else np.nan,
        "fraction_at_top": float(np.mean(y[-1] > (1.0 - top_fraction) * height0)),
    }
    sources = {"gap": None}
    if aggregate_id is not None:
        sources["engine"] = np.atleast_2d(np.asarray(aggregate_id))[-1]
    if well_ids is not None:
        sources["energy"] = np.asarray(well_ids)
    rows = []
    for source, ids in sources.items():
        smallest = min(int(m) for m in min_particles)
        table, _ = frame_aggregates(x[-1], y[-1], radius, box_width, periodic_x, solid_density,
                                    water_density, gap_threshold, smallest, density_definition,
                                    aggregate_ids=ids)
        for m in sorted({int(m) for m in min_particles}):
            sub = table[table["num_particles"] >= m]
            rows.append({**run_info, "aggregate_source": source, "min_particles": m,
                         **_aggregate_metrics(sub, radius.size, size_range, decrease_size),
                         **motion})
    return pd.DataFrame(rows)


def dataset_metrics(ds, run: str, well_depth_kT: float | None = None, **options) -> pd.DataFrame:
    """:func:`run_metrics` of a trajectory Dataset (:func:`claysed.analysis.read_trajectory`).

    With ``well_depth_kT``, the well rule (``energy`` source) is evaluated too, with the
    run's own force laws (its ``physics.*`` attributes)."""
    attrs = ds.attrs

    def attr(name, default=np.nan):
        value = attrs.get(name, default)
        return value.item() if hasattr(value, "item") else value

    info = {"run": run, "ionic_strength": float(attr("ionic_strength")),
            "surface_potential": float(attr("surface_potential")),
            "seed": int(attr("seed", -1))}
    time = ds["time"].to_numpy() if "time" in ds.coords else np.arange(ds.sizes["time"], dtype=float)
    ids = ds["aggregate_id"].to_numpy() if "aggregate_id" in ds else None
    if well_depth_kT is not None:
        from claysed.analysis.energy import PairPhysics, well_labels
        from claysed.analysis.io import particle_potentials

        options["well_ids"] = well_labels(
            ds["x"].to_numpy()[-1], ds["y"].to_numpy()[-1], ds["radius"].to_numpy(),
            particle_potentials(ds), float(attr("box_width")), bool(int(attr("periodic_x"))),
            PairPhysics.from_attrs(attrs), well_depth_kT)
    return run_metrics(
        ds["x"].to_numpy(), ds["y"].to_numpy(), ds["radius"].to_numpy(), time,
        float(attr("box_width")), bool(int(attr("periodic_x"))),
        float(attr("solid_density", constants.KAOLINITE_DENSITY)),
        float(attr("water_density", constants.WATER_DENSITY)), info, aggregate_id=ids,
        **options)


# --------------------------------------------------------------------------------------
# 2. Spread over seeds
# --------------------------------------------------------------------------------------

def spread(values) -> dict[str, float]:
    """``mean``, ``sd`` (ddof = 1; NaN for one value), ``min``, ``max`` and ``n`` of the
    finite entries of ``values`` (all NaN and n = 0 when there are none)."""
    v = np.asarray(values, float)
    v = v[np.isfinite(v)]
    if v.size == 0:
        return {"mean": np.nan, "sd": np.nan, "min": np.nan, "max": np.nan, "n": 0}
    return {"mean": float(v.mean()), "sd": float(v.std(ddof=1)) if v.size > 1 else np.nan,
            "min": float(v.min()), "max": float(v.max()), "n": int(v.size)}


def seed_spread(metrics: pd.DataFrame) -> pd.DataFrame:
    """Per (aggregate_source, min_particles, ionic_strength, surface_potential): every
    metric's mean, s.d., min, max and number of seeds with a value, as columns
    ``<metric>_{mean,sd,min,max,n}``."""
    keys = ["aggregate_source", "min_particles", "ionic_strength", "surface_potential"]
    rows = []
    for key, group in metrics.groupby(keys, sort=True):
        row = dict(zip(keys, key))
        row["num_runs"] = int(group["seed"].nunique())
        for m in METRICS:
            for stat, value in spread(group[m]).items():
                row[f"{m}_{stat}"] = value
        rows.append(row)
    return pd.DataFrame(rows)


# --------------------------------------------------------------------------------------
# 3. Verdicts
# --------------------------------------------------------------------------------------

def value_verdict(ours: float, low: float, high: float, tol: Tolerances) -> tuple[str, str]:
    """Verdict and its basis for one value against a claimed value or range ``[low, high]``
    (``high = inf`` for a lower bound)."""
    if not np.isfinite(ours):
        return "not testable", "no value of ours (no aggregates)"
    rel = relative_difference(ours, low, high) if np.isfinite(high) else min(0.0, (ours - low) / low)
    text = f"relative difference {rel:+.3f}"
    if abs(rel) <= tol.tolerance:
        return "reproduced", f"{text}, within {tol.tolerance:g}"
    if abs(rel) <= tol.partly_tolerance:
        return "partly", f"{text}, within {tol.partly_tolerance:g} but not {tol.tolerance:g}"
    return "not", f"{text}, beyond {tol.partly_tolerance:g}"


def trend_verdict(changes, direction: int, reference: float, tol: Tolerances) -> tuple[str, str]:
    """Verdict for a claimed change of sign ``direction`` (+1 rise, −1 fall), from the
    per-seed changes; ``reference`` sets the scale of ``min_change``.

    Reproduced: the claimed sign, larger than ``min_change`` × |reference| (a material
    change) and than ``trend_sigma`` × the s.d. over seeds (beyond the noise).  Partly:
    the claimed sign and material, but within the noise (or one seed, no s.d.).  Not: the
    other sign, or a change below ``min_change``.
    """
    s = spread(changes)
    if s["n"] == 0:
        return "not testable", "no seed with a value at both conditions"
    signed = direction * s["mean"]
    material = tol.min_change * abs(reference) if np.isfinite(reference) else 0.0
    noise = tol.trend_sigma * s["sd"] if np.isfinite(s["sd"]) else np.inf
    text = f"mean change {s['mean']:+.4g} (s.d. {s['sd']:.3g}, {s['n']} seeds)"
    if signed <= 0:
        return "not", f"{text}: not the claimed sign"
    if signed <= material:
        return "not", f"{text}: smaller than {tol.min_change:g} of {abs(reference):.4g}"
    if signed > noise:
        return "reproduced", f"{text}: claimed sign, beyond {tol.trend_sigma:g} s.d. and {tol.min_change:g} relative"
    return "partly", f"{text}: claimed sign, within {tol.trend_sigma:g} s.d. of the seeds"


def combine_verdicts(ends: list[str], trend: str) -> str:
    """A claim with a value at each end of a sweep and the trend between them."""
    if "not testable" in ends or trend == "not testable":
        return "not testable"
    if trend == "reproduced" and all(v == "reproduced" for v in ends):
        return "reproduced"
    if trend in ("reproduced", "partly") or all(v in ("reproduced", "partly") for v in ends):
        return "partly"
    return "not"


def all_verdict(verdicts) -> str:
    """One verdict for a claim made for several conditions ("for all ... values"):
    reproduced if reproduced at every one, not testable if testable at none, partly if
    at least partly reproduced at one, else not."""
    verdicts = list(verdicts)
    if not verdicts or all(v == "not testable" for v in verdicts):
        return "not testable"
    if all(v == "reproduced" for v in verdicts):
        return "reproduced"
    if any(v in ("reproduced", "partly") for v in verdicts):
        return "partly"
    return "not"


def _per_seed(metrics, metric, source, m, cond) -> pd.Series:
    """``metric`` of the runs at condition (I, ψ) ``cond``, indexed by seed."""
    sub = metrics[(metrics["aggregate_source"] == source) & (metrics["min_particles"] == m)]
    sel = np.isclose(sub["ionic_strength"], cond[0]) & np.isclose(sub["surface_potential"], cond[1])
    return sub[sel].set_index("seed")[metric].astype(float)


def _paired_changes(metrics, metric, source, m, low, high) -> pd.Series:
    """Per-seed ``metric(high) − metric(low)`` for conditions (I, ψ) ``low`` and ``high``
    (seeds present at both), indexed by seed."""
    a, b = _per_seed(metrics, metric, source, m, low), _per_seed(metrics, metric, source, m, high)
    common = a.index.intersection(b.index)
    return b.loc[common] - a.loc[common]


def _claim(claims: pd.DataFrame, claim_id: str) -> pd.Series:
    hit = claims[claims["claim_id"] == claim_id]
    if hit.empty:
        raise ConfigError(f"claims file has no claim {claim_id!r}")
    return hit.iloc[0]


def _condition_text(cond) -> str:
    return f"I = {cond[0]:g} M, psi = {cond[1] * 1e3:g} mV"


def reproduction_table(metrics: pd.DataFrame, claims: pd.DataFrame, ionic_sweep: dict,
                       potential_sweep: dict, tol: Tolerances, preset: str = "") -> pd.DataFrame:
    """The reproduction table (columns :data:`TABLE_COLUMNS`).

    Parameters
    ----------
    metrics : DataFrame
        :func:`run_metrics` rows of every run (any number of seeds).
    claims : DataFrame
        ``ExperimentalData.claims`` (SI values).
    ionic_sweep : dict
        ``{"values": [I...], "surface_potential": ψ}`` [mol/L, V]: the ionic-strength sweep.
    potential_sweep : dict
        ``{"values": [ψ...], "ionic_strength": I}``: the surface-potential sweep.
    """
    rows = []
    i_values = sorted(float(v) for v in ionic_sweep["values"])
    i_psi = float(ionic_sweep["surface_potential"])
    p_values = sorted(float(v) for v in potential_sweep["values"])
    p_ionic = float(potential_sweep["ionic_strength"])
    i_low, i_high = (i_values[0], i_psi), (i_values[-1], i_psi)
    p_low, p_high = (p_ionic, p_values[0]), (p_ionic, p_values[-1])
    variants = (metrics[["aggregate_source", "min_particles"]].drop_duplicates()
                .sort_values(["aggregate_source", "min_particles"]).itertuples(index=False))
    variants = [(v.aggregate_source, int(v.min_particles)) for v in variants]

    def add(claim, part, reference, condition, source, m, units, low, high, values, verdict,
            basis, overall=True):
        s = spread(values)
        rows.append({"preset": preset, "claim": claim, "part": part, "reference": reference,
                     "condition": condition, "aggregate_source": source, "min_particles": m,
                     "units": units, "claimed_low": low, "claimed_high": high,
                     "ours_mean": s["mean"], "ours_sd": s["sd"], "ours_min": s["min"],
                     "ours_max": s["max"], "num_seeds": s["n"], "verdict": verdict,
                     "overall": bool(overall), "basis": basis})

    def sweep_claim(name, id_low, id_high, cond_low, cond_high, direction, source, m):
        c_low, c_high = _claim(claims, id_low), _claim(claims, id_high)
        ends = []
        for cid, c, cond in ((id_low, c_low, cond_low), (id_high, c_high, cond_high)):
            v = _per_seed(metrics, "max_aggregate_density", source, m, cond)
            verdict, basis = value_verdict(spread(v)["mean"], c.value_low, c.value_high, tol)
            ends.append(verdict)
            add(name, f"max density at {_condition_text(cond)}", f"{c.file}:{cid}",
                _condition_text(cond), source, m, "kg m-3", c.value_low, c.value_high, v,
                verdict, basis, overall=False)
        changes = _paired_changes(metrics, "max_aggregate_density", source, m, cond_low,
                                  cond_high)
        claimed = c_high.value_low - c_low.value_low
        trend, basis = trend_verdict(changes, direction, c_low.value_low, tol)
        add(name, "change between the ends (per seed)", f"{c_low.file}:{id_low},{id_high}",
            f"{_condition_text(cond_low)} -> {_condition_text(cond_high)}", source, m,
            "kg m-3", claimed, claimed, changes, combine_verdicts(ends, trend),
            f"trend: {trend} ({basis}); ends: {', '.join(ends)}")
        return changes

    for source, m in variants:
        # maximum density against ionic strength, and against surface potential
        d_ionic = sweep_claim("max density rises with ionic strength",
                              "lu2008_max_density_I0.001", "lu2008_max_density_I1.0",
                              i_low, i_high, +1, source, m)
        d_potential = sweep_claim("max density falls with surface potential",
                                  "lu2008_max_density_psi50", "lu2008_max_density_psi250",
                                  p_low, p_high, -1, source, m)
        # relative increase 0.001 -> 1 M (conclusion 3: 25 %)
        c = _claim(claims, "lu2008_increase_25pct_ionic")
        a = _per_seed(metrics, "max_aggregate_density", source, m, i_low)
        b = _per_seed(metrics, "max_aggregate_density", source, m, i_high)
        common = a.index.intersection(b.index)
        rel = (b.loc[common] / a.loc[common] - 1.0).to_numpy(float)
        verdict, basis = value_verdict(spread(rel)["mean"], c.value_low, c.value_high, tol)
        add("max density rises by 25 % from 0.001 to 1 M", "relative increase (per seed)",
            f"{c.file}:{c.claim_id}", f"{_condition_text(i_low)} -> {_condition_text(i_high)}",
            source, m, "1", c.value_low, c.value_high, rel, verdict, basis)
        # ionic strength matters more than potential: |change along I| - |change along psi|
        name = "ionic strength matters more than surface potential"
        quote_section, _ = TREND_QUOTES["ionic_strength_more_than_potential"]
        common = d_ionic.index.intersection(d_potential.index)
        excess = d_ionic.loc[common].abs() - d_potential.loc[common].abs()
        c_i0, c_i1 = (_claim(claims, k) for k in ("lu2008_max_density_I0.001", "lu2008_max_density_I1.0"))
        c_p0, c_p1 = (_claim(claims, k) for k in ("lu2008_max_density_psi50", "lu2008_max_density_psi250"))
        claimed = abs(c_i1.value_low - c_i0.value_low) - abs(c_p1.value_low - c_p0.value_low)
        verdict, basis = trend_verdict(excess, +1, c_i0.value_low, tol)
        add(name, "abs. change along I minus abs. change along psi of max density (per seed)",
            f"quote: {quote_section}; {c_i0.file}:lu2008_max_density_I0.001,I1.0,psi50,psi250",
            "both sweeps", source,
            m, "kg m-3", claimed, claimed, excess, verdict, basis)
        # asymptote near 1.60 g/cm3 at high ionic strength
        c = _claim(claims, "lu2008_asymptotic_max_density")
        top = _per_seed(metrics, "max_aggregate_density", source, m, i_high)
        v_verdict, v_basis = value_verdict(spread(top)["mean"], c.value_low, c.value_high, tol)
        add("asymptote near 1.60 g/cm3", f"max density at {_condition_text(i_high)}",
            f"{c.file}:{c.claim_id}", _condition_text(i_high), source, m, "kg m-3",
            c.value_low, c.value_high, top, v_verdict, v_basis, overall=len(i_values) < 3)
        if len(i_values) >= 3:
            prev = (i_values[-2], i_psi)
            last = _paired_changes(metrics, "max_aggregate_density", source, m, prev, i_high)
            whole = _paired_changes(metrics, "max_aggregate_density", source, m, i_low, i_high)
            common = last.index.intersection(whole.index)
            with np.errstate(divide="ignore", invalid="ignore"):
                share = (last.loc[common] / whole.loc[common]).to_numpy(float)
            share = share[np.isfinite(share)]
            s = spread(share)
            if s["n"] == 0:
                verdict, basis = "not testable", "no seed with a rise to divide by"
            elif s["mean"] <= tol.asymptote_share and spread(whole)["mean"] > 0:
                verdict, basis = "reproduced", f"last step holds {s['mean']:.2f} <= {tol.asymptote_share:g} of the rise"
            elif spread(whole)["mean"] > 0:
                verdict, basis = "not", f"last step holds {s['mean']:.2f} > {tol.asymptote_share:g} of the rise"
            else:
                verdict, basis = "not", "no rise with ionic strength"
            add("asymptote near 1.60 g/cm3", "share of the rise in the last ionic-strength step",
                f"{c.file}:{c.claim_id}", f"{_condition_text(prev)} -> {_condition_text(i_high)}",
                source, m, "1", 0.0, tol.asymptote_share, share,
                combine_verdicts([v_verdict], verdict),
                f"saturation: {verdict} ({basis}); value at the top: {v_verdict}")
        # size of the densest bin: 8-10 um "for all the three values of ionic strength"
        c = _claim(claims, "lu2008_size_at_max_density")
        per_condition = []
        for i in i_values:
            v = _per_seed(metrics, "size_at_max_binned_density", source, m, (i, i_psi))
            verdict, basis = value_verdict(spread(v)["mean"], c.value_low, c.value_high, tol)
            per_condition.append(verdict)
            add("density peaks at 8-10 um", "size of the densest size bin",
                f"{c.file}:{c.claim_id}", _condition_text((i, i_psi)), source, m, "m",
                c.value_low, c.value_high, v, verdict, basis, overall=False)
        add("density peaks at 8-10 um", "every ionic strength of the sweep",
            f"{c.file}:{c.claim_id}", f"I = {', '.join(f'{i:g}' for i in i_values)} M",
            source, m, "m", c.value_low, c.value_high, [], all_verdict(per_condition),
            "per condition: " + ", ".join(per_condition))
        # density falls beyond ~15 um at high ionic strength
        c = _claim(claims, "lu2008_density_decrease_15um")
        ratio = _per_seed(metrics, "density_ratio_beyond", source, m, i_high)
        verdict, basis = trend_verdict(1.0 - ratio.to_numpy(float), +1, 1.0, tol)
        if spread(ratio)["n"] == 0:
            basis = f"no aggregate of {c.value_low * 1e6:g} um or more"
        add("density falls beyond ~15 um", "mean density beyond / densest bin below",
            f"{c.file}:{c.claim_id}", _condition_text(i_high), source, m, "1", np.nan, 1.0,
            ratio, verdict, basis)
        # 90 % of aggregates at 2-14 um, in every simulation: the worst condition
        c = _claim(claims, "lu2008_size_range_90pct")
        worst, worst_cond = None, None
        for cond in sorted({*((i, i_psi) for i in i_values), *((p_ionic, p) for p in p_values)}):
            v = _per_seed(metrics, "fraction_size_2_14um", source, m, cond)
            if spread(v)["n"] and (worst is None or spread(v)["mean"] < spread(worst)["mean"]):
                worst, worst_cond = v, cond
        values = worst if worst is not None else []
        verdict, basis = value_verdict(spread(values)["mean"], c.value_low, np.inf, tol)
        add("90 % of aggregates at 2-14 um", "share at 2-14 um, condition with the lowest",
            f"{c.file}:{c.claim_id}", _condition_text(worst_cond) if worst_cond else "none",
            source, m, "1", c.value_low, c.value_high, values, verdict, basis)
        # more flocculation at high ionic strength
        section, _ = TREND_QUOTES["flocculation_at_high_ionic_strength"]
        ch = _paired_changes(metrics, "fraction_aggregated", source, m, i_low, i_high)
        trend, trend_basis = trend_verdict(ch, +1, 1.0, tol)
        at_high = _per_seed(metrics, "fraction_aggregated", source, m, i_high)
        almost_all = ("not testable" if spread(at_high)["n"] == 0 else
                      value_verdict(spread(at_high)["mean"], 0.9, np.inf, tol)[0])
        add("more flocculation at high ionic strength", "share of particles in aggregates at high I",
            f"quote: {section} ('almost all of the particles')", _condition_text(i_high), source,
            m, "1", 0.9, np.nan, at_high, almost_all, "'almost all' read as >= 0.9",
            overall=False)
        overall = ("not testable" if "not testable" in (trend, almost_all) else
                   trend if trend != "reproduced" or almost_all == "reproduced" else "partly")
        add("more flocculation at high ionic strength", "change of the share of particles in aggregates",
            f"quote: {section}", f"{_condition_text(i_low)} -> {_condition_text(i_high)}",
            source, m, "1", np.nan, np.nan, ch, overall,
            f"trend: {trend} ({trend_basis}); almost all at high I: {almost_all}")
    # source-free motion claims (one set of rows; any variant carries the same numbers)
    source, m = variants[0] if variants else ("gap", 2)
    section, _ = TREND_QUOTES["flocculation_at_high_ionic_strength"]
    ch = _paired_changes(metrics, "mean_settling_velocity", source, m, i_low, i_high)
    ref = spread(_per_seed(metrics, "mean_settling_velocity", source, m, i_low))["mean"]
    verdict, basis = trend_verdict(ch, +1, ref, tol)
    add("faster settling at high ionic strength", "change of the mean settling speed",
        f"quote: {section}", f"{_condition_text(i_low)} -> {_condition_text(i_high)}", "any",
        np.nan, "m s-1", np.nan, np.nan, ch, verdict, basis)
    section, _ = TREND_QUOTES["fewer_particles_at_top"]
    ch = _paired_changes(metrics, "fraction_at_top", source, m, i_low, i_high)
    verdict, basis = trend_verdict(ch, -1, 1.0, tol)
    add("fewer particles left at the top", "change of the share of particles in the top",
        f"quote: {section}", f"{_condition_text(i_low)} -> {_condition_text(i_high)}", "any",
        np.nan, "1", np.nan, np.nan, ch, verdict, basis)
    c = _claim(claims, "lu2008_overestimate_10pct")
    add("about 10 % above the experiment", "model over experiment", f"{c.file}:{c.claim_id}",
        "all", "any", np.nan, "1", c.value_low, c.value_high, [], "not testable",
        "no experimental density with a source is available (data/experimental/README.md)")
    return pd.DataFrame(rows, columns=list(TABLE_COLUMNS))


# --------------------------------------------------------------------------------------
# Barriers of the preset's own force law, for the discussion
# --------------------------------------------------------------------------------------

def barrier_table(physics: dict, conditions, diameters=(1e-6, 5e-8), num_gaps: int = 400,
                  gap_max: float = 1e-6) -> pd.DataFrame:
    """Largest net pair force [N] outside the Born wall for equal pairs, per condition.

    Uses the preset's own double-layer law and ``double_layer_prefactor_scale`` (so the
    eps_r-omitted hypothesis gets its own barriers), the exact Hamaker law and the
    engine's temperature and permittivity.  Columns: ``ionic_strength``,
    ``surface_potential``, ``diameter``, ``barrier_height`` [N] (max of the net force on
    log-spaced gaps from ``born_gap`` to ``gap_max``; <= 0 means no barrier),
    ``barrier_gap`` [m], ``buoyant_weight`` [N], ``barrier_to_weight`` [1].
    """
    from claysed.electrolyte import debye_length

    gaps = np.logspace(np.log10(physics["born_gap"]), np.log10(gap_max), num_gaps)
    rows = []
    for ionic, potential in conditions:
        lam = debye_length(ionic, temperature=physics["temperature"],
                           relative_permittivity=physics["relative_permittivity"])
        for d in diameters:
            r = d / 2
            dl = forces.double_layer_force(gaps, r, r, potential, potential, lam,
                                           physics["double_layer_model"], physics["temperature"],
                                           physics["relative_permittivity"]) \
                if physics["double_layer_model"] != "none" else np.zeros_like(gaps)
            vdw = forces.van_der_waals_force(gaps, r, r, physics["hamaker_constant"],
                                             physics["van_der_waals_model"]) \
                if physics["van_der_waals_model"] != "none" else np.zeros_like(gaps)
            net = physics["double_layer_prefactor_scale"] * np.asarray(dl) + np.asarray(vdw)
            k = int(np.argmax(net))
            weight = float(forces.buoyant_weight(d, physics["solid_density"],
                                                 physics["water_density"], physics["gravity"]))
            rows.append({"ionic_strength": ionic, "surface_potential": potential,
                         "diameter": d, "barrier_height": float(net[k]),
                         "barrier_gap": float(gaps[k]), "buoyant_weight": weight,
                         "barrier_to_weight": float(net[k]) / weight})
    return pd.DataFrame(rows)


def verdict_counts(table: pd.DataFrame) -> dict[str, int]:
    """How many rows of each verdict."""
    return {v: int((table["verdict"] == v).sum()) for v in VERDICTS}


__all__ = ["AGGREGATE_SOURCES", "METRICS", "TABLE_COLUMNS", "TREND_QUOTES", "Tolerances",
           "VERDICTS", "all_verdict", "barrier_table", "combine_verdicts", "dataset_metrics",
           "reproduction_table", "run_metrics", "seed_spread", "spread", "trend_verdict",
           "value_verdict", "verdict_counts"]


# --------------------------------------------------------------------------------------
# The discussion page: an RST template filled from the tables (never typed numbers)
# --------------------------------------------------------------------------------------

def time_scales(physics: dict, duration: float, box_height: float,
                diameters=(1e-6, 5e-8)) -> list[dict]:
    """Stokes settling speed [m/s] of single spheres and the distance [m] each settles in
    ``duration`` [s], beside the box height [m] (how far the column can clear in a run)."""
    out = []
    for d in diameters:
        v = float(forces.stokes_velocity(d, physics["solid_density"], physics["water_density"],
                                         physics["viscosity"], physics["gravity"]))
        out.append({"diameter": d, "stokes_velocity": v, "distance": v * duration,
                    "box_height": box_height, "share_of_height": v * duration / box_height})
    return out


def _fmt(value, scale=1.0, digits=3):
    if value is None or not np.isfinite(value):
        return "n/a"
    return f"{value * scale:.{digits}g}"


def _pm(row, scale=1.0, digits=4):
    """'mean ± sd (min–max, n seeds)' of a table row."""
    if not row["num_seeds"]:
        return "no value"
    sd = "" if not np.isfinite(row["ours_sd"]) else f" ± {_fmt(row['ours_sd'], scale, 2)}"
    return (f"{_fmt(row['ours_mean'], scale, digits)}{sd} "
            f"({_fmt(row['ours_min'], scale, digits)}–{_fmt(row['ours_max'], scale, digits)}, "
            f"{int(row['num_seeds'])} seeds)")


_UNIT_DISPLAY = {"kg m-3": (1e-3, "g/cm³"), "m": (1e6, "µm"), "m s-1": (1e9, "nm/s"),
                 "1": (1.0, "")}


def discussion_context(presets: list[dict]) -> dict:
    """Everything the discussion template prints, formatted from the tables.

    Each entry of ``presets``: ``name``, ``note``, ``table`` (:func:`reproduction_table`),
    ``barriers`` (:func:`barrier_table`), ``metrics`` (:func:`run_metrics` rows),
    ``info`` (dict with ``time_scales``, ``duration``, ``min_particles``,
    ``tolerances``).
    """
    out = []
    claims_order = []
    for p in presets:
        table = p["table"]
        for c in table["claim"]:
            if c not in claims_order:
                claims_order.append(c)
    for p in presets:
        table, metrics, barriers, info = p["table"], p["metrics"], p["barriers"], p["info"]
        rows = []
        for r in table.to_dict("records"):
            scale, unit = _UNIT_DISPLAY.get(r["units"], (1.0, r["units"]))
            claimed = ("" if not np.isfinite(r["claimed_low"]) and not np.isfinite(r["claimed_high"])
                       else _fmt(r["claimed_low"], scale) if r["claimed_low"] == r["claimed_high"]
                       else f"{_fmt(r['claimed_low'], scale)}–{_fmt(r['claimed_high'], scale)}")
            mp = r["min_particles"]
            rows.append({**r, "claimed_text": claimed, "ours_text": _pm(r, scale), "unit": unit,
                         "variant": r["aggregate_source"] if pd.isna(mp)
                         else f"{r['aggregate_source']}, ≥{int(mp)}"})
        # per-condition aggregation by source (min_particles = the smallest)
        smallest = int(metrics["min_particles"].min()) if len(metrics) else 2
        largest = int(metrics["min_particles"].max()) if len(metrics) else 2
        conditions = []
        for (ionic, pot), g in metrics.groupby(["ionic_strength", "surface_potential"]):
            entry = {"condition": _condition_text((ionic, pot))}
            for source in AGGREGATE_SOURCES:
                for m in (smallest, largest):
                    sub = g[(g["aggregate_source"] == source) & (g["min_particles"] == m)]
                    if sub.empty:
                        continue
                    fa = spread(sub["fraction_aggregated"])
                    md = spread(sub["max_aggregate_density"])
                    entry[f"{source}_{m}_fraction"] = (f"{fa['mean']:.2f}" if fa["n"] else "n/a")
                    entry[f"{source}_{m}_density"] = (_fmt(md["mean"], 1e-3) if md["n"] else "none")
            b = barriers[np.isclose(barriers["ionic_strength"], ionic)
                         & np.isclose(barriers["surface_potential"], pot)]
            entry["barriers"] = "; ".join(
                (f"{d * 1e6:g} µm: {'none' if h <= 0 else f'{h:.2g} N = {w:.2g} × weight'}")
                for d, h, w in zip(b["diameter"], b["barrier_height"], b["barrier_to_weight"]))
            conditions.append(entry)
        def fraction_width(source):
            sub = metrics[(metrics["aggregate_source"] == source)
                          & (metrics["min_particles"] == smallest)]
            means = sub.groupby(["ionic_strength", "surface_potential"])["fraction_aggregated"].mean()
            return float(means.max() - means.min()) if len(means) else np.nan

        def fraction_range(source):
            sub = metrics[(metrics["aggregate_source"] == source)
                          & (metrics["min_particles"] == smallest)]
            means = sub.groupby(["ionic_strength", "surface_potential"])["fraction_aggregated"].mean()
            return (f"{means.min():.2f}–{means.max():.2f}" if len(means) else "n/a")

        def density_range(source, m):
            sub = metrics[(metrics["aggregate_source"] == source) & (metrics["min_particles"] == m)]
            means = sub.groupby(["ionic_strength", "surface_potential"])["max_aggregate_density"].mean()
            means = means[np.isfinite(means)]
            return (f"{means.min() * 1e-3:.3f}–{means.max() * 1e-3:.3f} g/cm³" if len(means)
                    else "none")

        gap_rows = metrics[(metrics["aggregate_source"] == "gap")
                           & (metrics["min_particles"] == smallest)]
        with_gap = gap_rows[gap_rows["num_aggregates"] > 0]
        gap_conditions = sorted({_condition_text((i, q)) for i, q in
                                 zip(with_gap["ionic_strength"], with_gap["surface_potential"])})
        motion = {}
        for r in rows:
            if r["claim"] in ("faster settling at high ionic strength",
                              "fewer particles left at the top"):
                motion[r["claim"]] = f"{r['ours_text']} {r['unit']}".strip()
        summary = {
            "gap_conditions": gap_conditions,
            "num_conditions": int(metrics.groupby(["ionic_strength", "surface_potential"]).ngroups),
            "gap_fraction": fraction_range("gap"), "engine_fraction": fraction_range("engine"),
            "energy_fraction": fraction_range("energy"),
            "density_gap_small": density_range("gap", smallest),
            "density_gap_large": density_range("gap", largest),
            "density_engine_small": density_range("engine", smallest),
            "density_engine_large": density_range("engine", largest),
            "motion": motion,
            "engine_fraction_constant": bool(fraction_width("engine") < 0.01),
            "paper_densities": ", ".join(sorted({
                f"{r['claimed_low'] * 1e-3:g} g/cm³" for r in rows
                if r["claim"].startswith("max density") and r["part"].startswith("max density at")})),
        }
        counts = {}
        for (source, mp), g in table.groupby(["aggregate_source", "min_particles"], dropna=False):
            key = source if pd.isna(mp) else f"{source}, ≥{int(mp)}"
            counts[key] = verdict_counts(g)
        out.append({"name": p["name"], "note": p["note"], "rows": rows, "conditions": conditions,
                    "summary": summary,
                    "counts": counts, "smallest": smallest, "largest": largest,
                    "time_scales": [{k: _fmt(v, s) for (k, s), v in zip(
                        (("diameter", 1e6), ("stokes_velocity", 1e6), ("distance", 1e6),
                         ("box_height", 1e6), ("share_of_height", 100)), t.values())}
                        for t in info["time_scales"]],
                    "duration": _fmt(info["duration"]),
                    "column_clears": bool(max(t["share_of_height"] for t in info["time_scales"]) >= 1),
                    "any_gap_aggregates": bool((metrics[metrics["aggregate_source"] == "gap"]
                                                ["num_aggregates"] > 0).any()),
                    "engine_available": bool((metrics["aggregate_source"] == "engine").any()),
                    "energy_available": bool((metrics["aggregate_source"] == "energy").any()),
                    "barrier_free": [c["condition"] for c in conditions if "none" in c["barriers"]],
                    "min_barrier_ratio": _fmt(float(barriers.loc[barriers["barrier_height"] > 0,
                                                                 "barrier_to_weight"].min())
                                              if (barriers["barrier_height"] > 0).any() else np.nan, 1, 2),
                    "tolerances": info["tolerances"]})
    survive = []
    for claim in claims_order:
        entry = {"claim": claim, "presets": [], "reproduced_by": [], "partly_by": []}
        for p in out:
            overall = [r for r in p["rows"] if r["claim"] == claim and r["overall"]]
            cells = [f"{r['variant']}: {r['verdict']}" for r in overall]
            entry["presets"].append({"name": p["name"], "text": "; ".join(cells) or "—"})
            for r in overall:
                if r["verdict"] == "reproduced":
                    entry["reproduced_by"].append(f"{p['name']} ({r['variant']})")
                elif r["verdict"] == "partly":
                    entry["partly_by"].append(f"{p['name']} ({r['variant']})")
        entry["reproduced_text"] = "; ".join(entry["reproduced_by"]) or "no model"
        entry["partly_text"] = "; ".join(entry["partly_by"]) or "—"
        survive.append(entry)
    return {"presets": out, "survive": survive, "verdicts": VERDICTS}


def render_discussion(template_text: str, presets: list[dict]) -> str:
    """The discussion page (RST) from the template and the presets' tables."""
    import jinja2

    env = jinja2.Environment(undefined=jinja2.StrictUndefined, trim_blocks=True,
                             lstrip_blocks=True, keep_trailing_newline=True)
    return env.from_string(template_text).render(**discussion_context(presets))


def rst_to_html(text: str) -> str:
    """A standalone HTML page of an RST text (docutils)."""
    from docutils.core import publish_string

    return publish_string(text, writer="html5",
                          settings_overrides={"report_level": 3, "halt_level": 5,
                                              "embed_stylesheet": True}).decode("utf-8")
