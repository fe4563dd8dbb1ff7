"""Named state of the engine's kernels, built in one place from a :class:`RunConfig`.

Numba compiles a ``typing.NamedTuple`` as a struct: ``p.kappa`` in a kernel costs what a
local float costs.  Three records travel into the kernels:

* :class:`Params`, the run's constants (floats, booleans and model codes), read-only;
* :class:`Bodies`, the per-particle arrays (positions and labels are updated in place);
* :class:`Rigid`, the per-cluster work arrays of one force evaluation (drag sums, drag
  centres, net forces and torques, per-particle velocities).

The neighbour list is its own record (:class:`claysed.engine.neighbours.Neighbours`).
Counters are a plain int64 array indexed by the ``C_*`` names below; status codes and
fault records are in :mod:`claysed.engine.faults`.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from claysed import constants, electrolyte, forces
from claysed.engine.config import neighbour_skin


class Params(NamedTuple):
    """Constants of one run, SI units."""

    box_w: float  # m, box width (the period when periodic)
    box_h: float  # m, box height (top wall height when top_wall)
    kappa: float  # 1/m, inverse Debye length
    eps_dl: float  # F/m, permittivity in the double-layer prefactor (times its scale)
    vt: float  # V, thermal voltage kT/e
    hamaker: float  # J
    born_gap: float  # m
    born_k: float  # N/m
    cutoff: float  # m, surface gap beyond which pair forces are zero
    skin: float  # m, Verlet skin
    capture_gap: float  # m
    stiffness_factor: float  # 1
    displacement_fraction: float  # 1
    dt_max: float  # s
    dt_min: float  # s
    max_penetration: float  # m below born_gap
    secondary_rate: float  # 1/s
    dt_fixed: float  # s; 0: adaptive Heun
    periodic: bool  # side boundary periodic (else hard walls)
    top_wall: bool  # hard top wall (else open or periodic)
    bonding: bool  # bonds and deposition (else no bonds and a hard floor)
    dl_model: int  # claysed.forces.kernels double-layer model code
    vdw_model: int  # claysed.forces.kernels van der Waals model code
    brownian: bool  # Brownian mode (claysed.engine.brownian)
    kT: float  # J, thermal energy
    seed: int  # key of the counter-based random numbers
    dt_brownian: float  # s, the Euler-Maruyama step
    inner_gap: float  # m, pairs closer than this feel no explicit force (-inf: deterministic)
    release_gap: float  # m, where a pair that escaped the inner zone is put
    periodic_y: bool = False  # y periodic with period box_h (domain.top_boundary: periodic; no floor)
    stick_at_contact: bool = False  # physics.sticking: contact (every pair reaching the inner gap bonds)
    brownian_displacement: float = 0.0  # m, rms step of the most mobile cluster (0: fixed step dt_brownian)
    lubrication: bool = False  # Honig lubrication along lines of centres (claysed.engine.hydro)
    cluster_hydro: bool = False  # Kirkwood-Riseman mobility of rigid clusters (claysed.engine.hydro)
    # Brownian mode: slots of the per-pair cache (Work.pairs; 0: paircache.default_slots);
    # its values are pure functions of the pair, so this changes memory and time, never a
    # result (claysed.engine.paircache)
    pair_cache: int = 0


class Bodies(NamedTuple):
    """Per-particle arrays, length N.  A cluster is indexed by its label, the lowest member
    index, so per-cluster values live at ``array[label]``."""

    x: np.ndarray  # m, centre, unwrapped (a cluster stays contiguous across the seam)
    y: np.ndarray  # m, centre height above the floor
    radius: np.ndarray  # m
    psi: np.ndarray  # V, surface potential
    zeta: np.ndarray  # kg/s, Stokes drag 3 pi mu d
    rot_drag: np.ndarray  # kg m^2/s, rotational drag pi mu d^3
    weight: np.ndarray  # N, gravity minus buoyancy
    label: np.ndarray  # int64, cluster label
    mobile: np.ndarray  # bool, per cluster label: False once deposited
    bond_time: np.ndarray  # s, when the particle first joined a cluster (NaN: never)


class Rigid(NamedTuple):
    """Work arrays of one rigid-cluster force evaluation, length N (per cluster at its
    label, or per particle where marked)."""

    czeta: np.ndarray  # kg/s, summed drag
    cx: np.ndarray  # m, drag centre
    cy: np.ndarray  # m
    cxi: np.ndarray  # kg m^2/s, rotational drag about the drag centre
    mobility: np.ndarray  # s/kg, per particle: mobility bound of its contact points
    fx: np.ndarray  # N, per particle: external plus pair force
    fy: np.ndarray  # N
    cfx: np.ndarray  # N, net force (Brownian mode while every cluster is one sphere: not written, the kicks read fx)
    cfy: np.ndarray  # N
    ctq: np.ndarray  # N m, net torque about the drag centre
    vx: np.ndarray  # m/s, per particle velocity
    vy: np.ndarray  # m/s
    # Brownian mode, in w.rig_p (the step's kick: cfx, cfy, ctq), per cluster of two or
    # more members: cos and sin of its turn ctq (brownian._turns), once per cluster
    turn_cos: np.ndarray
    turn_sin: np.ndarray
    # Kirkwood-Riseman cluster mobility (claysed.engine.hydro), per cluster at its label:
    hon: np.ndarray  # bool[1], on (set by hydro.begin from Params.cluster_hydro)
    hsig: np.ndarray  # int64[n, 3], members' count, index sum, squared-index sum when stored (-1: none)
    href: np.ndarray  # int64[n], the reference member that carries the orientation
    hbody: np.ndarray  # float64[n, 8], Mxx, Mxy, Myy, Mrr, centre of mobility and reference member from the label member, stored frame
    hlab: np.ndarray  # float64[n, 4], Mxx, Mxy, Myy (m/(N s)), Mrr (1/(N m s)) in the lab frame now
    # members grouped by cluster (hydro._members), kept while the labels stay hlabel:
    hlabel: np.ndarray  # int64[n], the labels they were grouped for (-1: none yet)
    horder: np.ndarray  # int64[n], members of cluster c at horder[hfirst[c]:hfirst[c + 1]]
    hfirst: np.ndarray  # int64[n + 1]
    # lubrication's scratch (hydro.lubricate, hydro.lubricate_kicks), per cluster at its label:
    hmob: np.ndarray  # float64[n, 5], each cluster's mobility row (hydro._mobilities)
    hrate: np.ndarray  # float64[6, n]: rows 0-2 the rates (or a Brownian step's kicks) being swept (rows 3-5 unused since session 11)
    hbound: np.ndarray  # float64[n], per member: its contact-point mobility bound from its cluster's stored tensor (hydro._store)


_PLAIN = Rigid._fields.index("hon")  # the float64[n] fields at the head of Rigid


def new_rigid(n: int, hydro: bool = True) -> Rigid:
    """Work arrays for n particles; without ``hydro`` (neither physics.lubrication nor
    physics.cluster_hydrodynamics) the hydrodynamics arrays hold one row, never read
    (hydro.begin refuses such a record when either is on)."""
    plain = [np.empty(n) for _ in range(_PLAIN)]
    m = n if hydro else 1
    return Rigid(*plain, np.zeros(1, np.bool_), np.full((m, 3), -1, np.int64), np.zeros(m, np.int64),
                 np.zeros((m, 8)), np.zeros((m, 4)), np.full(m, -1, np.int64), np.zeros(m, np.int64),
                 np.zeros(m + 1, np.int64), np.zeros((m, 5)), np.zeros((6, m)), np.zeros(m))


# counters (int64 array) accumulated by the integrators
C_STEPS, C_REBUILDS, C_PRIMARY, C_DEPOSITIONS, C_SECONDARY, C_STIFF_LIMITED, C_DISP_LIMITED = range(7)
C_CORRECTOR_REJECTED, C_BARRIER_ESCAPES, C_BARRIER_CAPTURES = 7, 8, 9
C_TRAP_BONDS, C_TRAP_FALLS, C_TRAP_ESCAPES = 10, 11, 12
C_LUB_SWEEPS, C_LUB_UNCONVERGED = 13, 14  # deterministic lubrication (hydro.lubricate)
COUNTER_NAMES = ("steps", "neighbour_rebuilds", "primary_bonds", "depositions", "secondary_bonds",
                 "steps_stiffness_limited", "steps_displacement_limited", "corrector_rejections",
                 "barrier_escapes", "barrier_captures", "trap_bonds", "trap_falls", "trap_escapes",
                 "lubrication_sweeps", "lubrication_unconverged")
NUM_COUNTERS = len(COUNTER_NAMES)

# A pair that escapes the inner zone is put at this multiple of the inner gap: far enough
# that it does not re-enter at once, near enough that the zone [capture gap, release gap]
# rarely holds a resolved secondary well (barrier.inner_gap refuses one that traps).
RELEASE_FACTOR = 1.25


def make_params(config, box_width: float, box_height: float, inner_gap: float = -math.inf) -> Params:
    """The kernels' constants from a validated RunConfig, the box of its initial state and,
    in Brownian mode, the inner gap (:func:`claysed.engine.barrier.inner_gap`)."""
    ph, nu, dom = config.physics, config.numerics, config.domain
    debye = float(electrolyte.debye_length(ph.ionic_strength, ph.temperature, ph.relative_permittivity))
    return Params(
        box_w=float(box_width),
        box_h=float(box_height),
        kappa=1.0 / debye,
        eps_dl=constants.VACUUM_PERMITTIVITY * ph.relative_permittivity * ph.double_layer_prefactor_scale,
        vt=float(electrolyte.thermal_voltage(ph.temperature)),
        hamaker=float(ph.hamaker_constant),
        born_gap=float(ph.born_gap),
        born_k=float(ph.born_stiffness),
        cutoff=float(nu.interaction_cutoff),
        skin=float(neighbour_skin(config)),
        capture_gap=float(nu.capture_gap),
        stiffness_factor=float(nu.stiffness_factor),
        displacement_fraction=float(nu.displacement_fraction),
        dt_max=float(nu.max_time_step),
        dt_min=float(nu.min_time_step),
        max_penetration=float(nu.max_born_penetration),
        secondary_rate=float(nu.secondary_bond_rate),
        dt_fixed=float(nu.fixed_time_step or 0.0),
        periodic=dom.side_boundary == "periodic",
        top_wall=dom.top_boundary == "wall",
        bonding=bool(nu.bonding),
        dl_model=int(forces.model_code("double_layer", ph.double_layer_model)),
        vdw_model=int(forces.model_code("van_der_waals", ph.van_der_waals_model)),
        brownian=bool(ph.brownian),
        kT=constants.BOLTZMANN * ph.temperature,
        seed=int(config.seed),
        dt_brownian=float(nu.brownian_time_step),
        inner_gap=float(inner_gap),
        release_gap=RELEASE_FACTOR * float(inner_gap) if math.isfinite(inner_gap) else -math.inf,
        periodic_y=dom.top_boundary == "periodic",
        stick_at_contact=ph.sticking == "contact",
        brownian_displacement=float(nu.brownian_displacement or 0.0),
        lubrication=ph.lubrication == "honig",
        cluster_hydro=ph.cluster_hydrodynamics == "kirkwood_riseman",
    )


def make_bodies(config, initial, x, y, label, mobile, bond_time) -> Bodies:
    """Per-particle arrays: drag, rotational drag and buoyant weight from the sizes."""
    ph = config.physics
    diameter = 2.0 * initial.radius
    zeta = np.asarray(forces.stokes_drag_coefficient(diameter, ph.viscosity), dtype=float)  # Eqs. 3-5
    rot_drag = math.pi * ph.viscosity * diameter**3  # 8 pi mu a^3 of each sphere
    weight = np.asarray(forces.buoyant_weight(diameter, ph.solid_density, ph.water_density, ph.gravity),
                        dtype=float)
    return Bodies(x, y, np.asarray(initial.radius, dtype=float), np.asarray(initial.surface_potential, dtype=float),
                  zeta, np.asarray(rot_drag, dtype=float), weight, label, mobile, bond_time)


class Work(NamedTuple):
    """Work space of one integrator call, allocated once per run in plain Python."""

    rig: Rigid  # the force evaluation at the step's start
    rig_p: Rigid  # the Heun corrector's evaluation at the predicted positions
    xp: np.ndarray  # m, predicted positions
    yp: np.ndarray
    push: np.ndarray  # float64[4 n], wall overlaps per cluster
    pairs: object  # paircache.PairCache: Brownian capture probabilities and wells per pair i n + j
    traps: object  # traps.Traps: Brownian mode's reversible bonds and permanent groups


def new_work(label: np.ndarray, params: Params | None = None) -> Work:
    """Work space for N = label.size particles whose current clusters (``label``) are all
    permanently bonded (trap bonds, if any, are restored by the caller).  ``params`` sizes
    the hydrodynamics arrays and the pair cache (None: every array full, the default cache)."""
    from claysed.engine.paircache import default_slots, new_pair_cache
    from claysed.engine.traps import new_traps

    n = label.size
    hydro = params is None or params.lubrication or params.cluster_hydro
    slots = params.pair_cache if params is not None and params.pair_cache > 0 else default_slots(n)
    return Work(new_rigid(n, hydro), new_rigid(n, hydro), np.empty(n), np.empty(n), np.empty(4 * n),
                new_pair_cache(slots), new_traps(label))
