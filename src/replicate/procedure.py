"""The numerical procedure, Eqs. (8)-(22): time-stepping of the decelerating, abrading projectile.

Two schemes share the model (Eqs. (7), (13), (17)) and differ in how they represent the nose:

``scheme="godunov"`` (default)
    The nose profile h = f(r) on a radial grid, moved as a Hamilton-Jacobi front with Godunov's
    flux (:mod:`replicate.schemes.godunov`); explicit midpoint time integration (second order) or
    forward Euler. Converges to the viscosity solution, keeps the contour valid, and removes
    exactly the mass that Eq. (4) prescribes.
``scheme="paper"``
    Nodes on the contour moved along averaged normals, Eqs. (8)-(22) in the paper's order with
    a_0 = 0 and the deceleration held constant over each step (:mod:`replicate.schemes.paper`).

Options shared by both schemes: ``law`` (:data:`LAWS`: Eq. (7), or wear by sliding work) and
``crater`` (Forrestal's entry phase over the first 4a); the paper scheme also takes a tip rule,
``tip`` (:data:`TIP_RULES`). The defaults are the paper's model.

Both stop when Vz reaches 0 inside a step (the step is shortened so that it ends at Vz = 0), when
the nose is abraded back to the tail ("nose exhausted"), or at a time or step limit; the paper
scheme also stops where it breaks down (:data:`REASONS`). Only a run that stopped with a physical
history is ``valid``. Every array is SI: m, kg, s, m/s, Pa.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import pandas as pd

from . import _validate as check
from .closed_form import rigid_duration
from .contour import Nose
from .forcing import Forcing, intact_force, intact_integrals
from .geometry import Projectile
from .laws import P_PAPER, Q_PAPER, abrasion_coefficient, check_pq, velocities
from .schemes import SCHEMES as SCHEME_CLASSES
from .stepping import Control, Model
from .target import Target

SCHEMES = tuple(SCHEME_CLASSES)
INTEGRATORS = ("midpoint", "euler")
#: Tip rules of the paper scheme, indexed by the kernels' codes (:mod:`replicate.stepping`):
#: "mirror" (the first segment bisected with its mirror image: angle 0 at the tip, which never
#: moves without friction), "one-sided" (the tip node takes the first segment's angle),
#: "remesh" (one-sided angle; the tip node moves back along the axis with the first segment's
#: recession, and the nodes are redistributed by arc length every
#: :data:`replicate.schemes.paper.REMESH_EVERY` steps). The default scheme takes only "mirror":
#: it has no tip node, and its slopes are mirror-symmetric about the axis.
TIP_RULES = ("mirror", "one-sided", "remesh")
#: Wear laws, indexed by :data:`replicate.abrasion.PAPER` and ``SLIDING``: "paper" is Eq. (7);
#: "sliding" makes the recession speed proportional to the sliding work sigma_n Vz cos(theta),
#: scaled so that the intact nose loses mass at Eq. (4)'s rate (:mod:`replicate.abrasion`).
LAWS = ("paper", "sliding")
#: Depth of Forrestal's crater in shank radii a (``crater=True``).
CRATER_RADII = 4.0
#: Why a run ended, indexed by the kernels' codes (:mod:`replicate.stepping`). Only "stopped" can
#: be valid; the last four are breakdowns of the paper scheme, detected after every step:
#: "folded contour" (h decreases along it, or a radius leaves [0, a]), "thrust" (the resisting
#: force is not positive while the projectile moves), "mass gain" and "collapsed while moving"
#: (every node but the junction on the axis, within 1 % of a, while the projectile moves).
REASONS = (
    "stopped",
    "nose exhausted",
    "time limit",
    "step limit",
    "folded contour",
    "thrust",
    "mass gain",
    "collapsed while moving",
)
#: Mass may rise by this fraction of m0 within a run (floating-point rounding of the sums).
MASS_ROUNDING = 1e-12
#: Default largest time step per scheme in s (see :class:`Numerics`).
DEFAULT_DT = {name: method.default_dt for name, method in SCHEME_CLASSES.items()}
#: Largest time step per scheme as a fraction of the rigid penetration time
#: (:func:`replicate.closed_form.rigid_duration`). The paper scheme is first order and takes its
#: first step without deceleration (a_0 = 0), so its error grows as dt over that time.
DT_FRACTION = {name: method.dt_fraction for name, method in SCHEME_CLASSES.items()}


@dataclass(frozen=True)
class Numerics:
    """Numerical parameters of the procedure.

    Parameters
    ----------
    dt : float or None
        Largest time step Delta t in s; None takes the scheme's default, :data:`DEFAULT_DT`,
        capped at :data:`DT_FRACTION` of the rigid penetration time. A ``dt`` above that fraction
        is refused. The default scheme also keeps the front's CFL number below ``cfl``; the
        paper scheme uses ``dt`` throughout (Eq. (22)). No step ends past ``t_max``.
    nodes : int
        Number of cells on the nose (radial cells for ``godunov``, contour segments for ``paper``).
    integrator : {"midpoint", "euler"}
        Time integration of the default scheme (ignored by ``paper``, which is Euler-type).
    cfl : float
        Largest Courant number of the front, 0 < cfl <= 1.
    t_max : float
        Time limit in s.
    max_steps : int
        Step limit.

    Notes
    -----
    The defaults come from the book's convergence study: with them the default scheme's depth
    and mass loss are within 0.1 % of the refined solution over 200-1500 m/s for the paper's
    two cases. The paper's scheme is first order in time (a_0 = 0 and a constant deceleration
    per step), so it needs a much smaller step.
    """

    dt: float | None = None
    nodes: int = 128
    integrator: str = "midpoint"
    cfl: float = 0.5
    t_max: float = 0.1
    max_steps: int = 2_000_000

    def __post_init__(self):
        if self.dt is not None:
            object.__setattr__(self, "dt", check.finite("dt", self.dt, gt=0, unit="s"))
        object.__setattr__(self, "nodes", check.integer("nodes", self.nodes, ge=4))
        check.choice("integrator", self.integrator, INTEGRATORS)
        object.__setattr__(self, "cfl", check.finite("cfl", self.cfl, gt=0, le=1))
        object.__setattr__(self, "t_max", check.finite("t_max", self.t_max, gt=0, unit="s"))
        object.__setattr__(self, "max_steps", check.integer("max_steps", self.max_steps, ge=1))


@dataclass(frozen=True)
class Result:
    """Outcome of one penetration: final values, time histories and the final nose.

    Attributes
    ----------
    velocity : float
        Striking velocity Vs in m/s.
    depth : float
        Depth of penetration in m.
    mass_loss : float
        (m0 - m_final) / m0, a fraction.
    reason : str
        Why the run ended, one of :data:`REASONS`: "stopped", "nose exhausted", "time limit",
        "step limit", or a breakdown of the paper scheme ("folded contour", "thrust", "mass
        gain", "collapsed while moving").
    valid : bool
        True only if the run ended with ``reason == "stopped"`` and its history is physical:
        velocity and mass never increase (mass up to a rounding tolerance of
        :data:`MASS_ROUNDING` m0), the final nose is valid (:attr:`Nose.valid`) and the depth is
        finite. With ``record=False`` (:func:`sweep`) only the first and last rows are kept.
    depth : float
        Displacement of the body in m (of the original tip position) at the end of the run.
    tip_recession : float
        How far in m the foremost point of nose material (:attr:`Nose.front`) has moved back from
        the original tip; 0 for rigid runs.
    tip_depth : float
        Final position in m of the foremost point of the nose in the target: ``depth -
        tip_recession``.
    t, z, v, a, m : ndarray
        Histories of time (s), depth (m), velocity (m/s), deceleration (m/s^2, positive) and mass (kg).
    nose, nose_initial : Nose
        Final and initial contours.
    """

    velocity: float
    depth: float
    mass_loss: float
    reason: str
    valid: bool
    tip_depth: float
    tip_recession: float
    t: np.ndarray
    z: np.ndarray
    v: np.ndarray
    a: np.ndarray
    m: np.ndarray
    nose: Nose
    nose_initial: Nose
    scheme: str
    abrasion: bool
    steps: int
    numerics: Numerics
    inputs: dict = field(repr=False)

    @property
    def duration(self) -> float:
        """Time from impact to the end of the run in s."""
        return float(self.t[-1])

    def to_dict(self, history: bool = False) -> dict:
        """The run as JSON-serialisable plain numbers, strings and lists, units in the keys (SI).

        Keys: the final values (``depth_m``, ``tip_depth_m``, ``tip_recession_m``, ``mass_loss``
        as a fraction, ``final_mass_kg``, ``nose_length_m``, ``duration_s``, ``steps``,
        ``reason``, ``valid``, ``scheme``, ``abrasion``, ``striking_velocity_m_s``), ``inputs``
        (projectile, target and forcing as dicts of their fields, and every other option of the
        run) and ``numerics``. With ``history=True`` also ``history`` (t_s, z_m, v_m_s, a_m_s2,
        m_kg) and the contours ``nose`` and ``nose_initial`` (r_m, h_m).
        """
        import dataclasses  # only this method needs it (the rest of the module is the solver's)

        units = {  # field -> key with its SI unit
            "mass": "mass_kg",
            "diameter": "diameter_m",
            "length": "length_m",
            "tip_radius": "tip_radius_m",
            "yield_strength": "yield_strength_Pa",
            "strength": "strength_Pa",
            "A": "A_Pa",
            "B": "B_Pa_s_m",
            "C": "C_kg_m3",
            "dt": "dt_s",
            "t_max": "t_max_s",
        }

        def plain(value):
            if dataclasses.is_dataclass(value):
                fields = dataclasses.asdict(value)
                if isinstance(value, (Projectile, Target)):
                    fields["density_kg_m3"] = fields.pop("density")
                return {units.get(k, k): plain(v) for k, v in fields.items()}
            if isinstance(value, np.ndarray):
                return value.tolist()
            return value.item() if isinstance(value, np.generic) else value

        out = {
            "striking_velocity_m_s": self.velocity,
            "depth_m": self.depth,
            "tip_depth_m": self.tip_depth,
            "tip_recession_m": self.tip_recession,
            "mass_loss": self.mass_loss,
            "final_mass_kg": float(self.m[-1]),
            "nose_length_m": self.nose.length,
            "duration_s": self.duration,
            "steps": self.steps,
            "reason": self.reason,
            "valid": self.valid,
            "scheme": self.scheme,
            "abrasion": self.abrasion,
            "inputs": {k: plain(v) for k, v in self.inputs.items()},
            "numerics": plain(self.numerics),
        }
        if history:
            hist = {"t_s": self.t, "z_m": self.z, "v_m_s": self.v, "a_m_s2": self.a, "m_kg": self.m}
            out["history"] = {key: values.tolist() for key, values in hist.items()}
            for name, nose in (("nose", self.nose), ("nose_initial", self.nose_initial)):
                out[name] = {"r_m": nose.r.tolist(), "h_m": nose.h.tolist()}
        return out


def simulate(
    projectile: Projectile,
    target: Target,
    velocity: float,
    *,
    forcing: Forcing | None = None,
    abrasion: bool = True,
    p: float = P_PAPER,
    q: float = Q_PAPER,
    friction: float = 0.0,
    scheme: str = "godunov",
    numerics: Numerics | None = None,
    tip: str = "mirror",
    law: str = "paper",
    crater: bool = False,
) -> Result:
    """Run the procedure of Eqs. (8)-(22) for one striking velocity.

    Parameters
    ----------
    projectile, target : Projectile, Target
    velocity : float
        Striking velocity Vs in m/s, 0 < Vs <= 5000.
    forcing : Forcing, optional
        Eq. (17) coefficients; default :meth:`Forcing.forrestal` of the target.
    abrasion : bool
        Abrade the nose (Eq. (13)); False gives the rigid projectile.
    p, q : float
        Constants of Eq. (2), dimensionless.
    friction : float
        Friction coefficient mu, 0 <= mu <= 1 (the paper uses 0).
    scheme : {"godunov", "paper"}
    numerics : Numerics, optional
    tip : {"mirror", "one-sided", "remesh"}
        The paper scheme's tip rule (:data:`TIP_RULES`); the default scheme accepts only
        "mirror".
    law : {"paper", "sliding"}
        The local wear law (:data:`LAWS`): Eq. (7), or recession proportional to the sliding
        work sigma_n Vt, with the intact nose losing mass at Eq. (4)'s rate.
    crater : bool
        Forrestal's entry phase: while the displacement is below 4a the resisting force is
        c z, c chosen so that it meets the intact rigid nose's tunnel force at z = 4a with the
        velocity V1 there (:func:`crater_slope`); the nose load, and so the abrasion, is scaled
        by the same factor. Its rigid limit is :func:`replicate.forrestal_depth`.

    Returns
    -------
    Result
    """
    if np.ndim(velocity) != 0:
        raise ValueError(
            f"velocity must be one number in m/s (use sweep for many), got {velocity!r}"
        )
    v = float(velocities(velocity, "velocity"))
    return _run(
        projectile,
        target,
        np.array([v]),
        forcing,
        abrasion,
        p,
        q,
        friction,
        scheme,
        numerics,
        record=True,
        options=(tip, law, crater),
    )[0]


def sweep(
    projectile: Projectile,
    target: Target,
    velocities_m_s,
    *,
    forcing: Forcing | None = None,
    abrasion: bool = True,
    p: float = P_PAPER,
    q: float = Q_PAPER,
    friction: float = 0.0,
    scheme: str = "godunov",
    numerics: Numerics | None = None,
    tip: str = "mirror",
    law: str = "paper",
    crater: bool = False,
) -> pd.DataFrame:
    """Run the procedure for many striking velocities at once (batched), one row per velocity.

    Parameters are those of :func:`simulate`, with ``velocities_m_s`` an array of velocities in m/s.

    Returns
    -------
    pandas.DataFrame
        Columns ``striking_velocity_m_s``, ``depth_m``, ``tip_depth_m``, ``tip_recession_m``,
        ``mass_loss`` (fraction), ``final_mass_kg``, ``nose_length_m``, ``duration_s``, ``steps``,
        ``reason``, ``valid`` (see :class:`Result`).
    """
    v = velocities(velocities_m_s, "velocities").ravel()
    results = _run(
        projectile,
        target,
        v,
        forcing,
        abrasion,
        p,
        q,
        friction,
        scheme,
        numerics,
        record=False,
        options=(tip, law, crater),
    )
    return pd.DataFrame(
        {
            "striking_velocity_m_s": v,
            "depth_m": [r.depth for r in results],
            "tip_depth_m": [r.tip_depth for r in results],
            "tip_recession_m": [r.tip_recession for r in results],
            "mass_loss": [r.mass_loss for r in results],
            "final_mass_kg": [float(r.m[-1]) for r in results],
            "nose_length_m": [r.nose.length for r in results],
            "duration_s": [r.duration for r in results],
            "steps": [r.steps for r in results],
            "reason": [r.reason for r in results],
            "valid": np.array([r.valid for r in results], dtype=bool),
        }
    )


# --------------------------------------------------------------------------------------------


def _time_step(method, dt, projectile, forcing, velocity):
    """The largest step in s for one run: ``dt`` checked, or the default capped (see Numerics)."""
    limit = method.dt_fraction * rigid_duration(projectile, forcing, velocity)
    if dt is None:
        return min(method.default_dt, limit)
    if dt > limit:
        raise ValueError(
            f"dt {dt:g} s is too large for scheme={method.name!r} at {velocity:g} m/s: it must be "
            f"at most {method.dt_fraction:g} of the rigid penetration time, {limit:.3g} s "
            "(or pass dt=None for the scheme's default)"
        )
    return dt


def crater_slope(projectile: Projectile, forcing: Forcing, velocity: float, friction: float = 0.0):
    """Forrestal's crater: the slope c in N/m of its force F = c z and the velocity V1 in m/s at 4a.

    Forrestal et al. (refs. [5], [6]) take the force to grow linearly over a crater of depth 4a
    and to meet the tunnel force there: c 4a = F0(V1), F0(V) = A J0 + B V J1 + C V^2 J2 the
    force of Eq. (17) on the intact rigid nose (:func:`replicate.forcing.intact_force`), and the
    crater takes the kinetic energy m (Vs^2 - V1^2) / 2 = c (4a)^2 / 2 = 2a F0(V1). That is a
    quadratic in V1; where it has no positive root the projectile stops in the crater, V1 = 0
    and c = F0(0) / (4a). With B = 0 and mu = 0 this is Forrestal's
    V1^2 = (m Vs^2 - 4 pi a^3 A) / (m + 4 pi a^3 N* C).

    Parameters
    ----------
    projectile : Projectile
    forcing : Forcing
    velocity : float
        Striking velocity Vs in m/s.
    friction : float
        Friction coefficient mu, 0 <= mu <= 1.

    Returns
    -------
    tuple of float
        (c in N/m, V1 in m/s).
    """
    check.instance("projectile", projectile, Projectile)
    check.instance("forcing", forcing, Forcing)
    vs = float(velocities(velocity, "velocity"))
    j0, j1, j2 = intact_integrals(projectile, friction)[:3]
    m, depth = projectile.mass, CRATER_RADII * projectile.radius
    quad = m + depth * forcing.C * j2  # m (Vs^2 - V1^2) = depth * F0(V1)
    lin = depth * forcing.B * j1
    const = depth * forcing.A * j0 - m * vs * vs
    v1 = 0.0 if const >= 0 else (-lin + np.sqrt(lin * lin - 4.0 * quad * const)) / (2.0 * quad)
    return intact_force(forcing, (j0, j1, j2), v1) / depth, float(v1)


def _run(
    projectile, target, v0, forcing, abrasion, p, q, friction, scheme, numerics, record, options
):
    """Validate the inputs once, then run the chosen scheme's kernel for each striking velocity."""
    check.instance("projectile", projectile, Projectile)
    check.instance("target", target, Target)
    forcing = Forcing.forrestal(target) if forcing is None else forcing
    check.instance("forcing", forcing, Forcing)
    p, q = check_pq(p, q)
    mu = check.friction(friction)
    check.choice("scheme", scheme, SCHEMES)
    numerics = check.instance("numerics", Numerics() if numerics is None else numerics, Numerics)
    if not isinstance(abrasion, bool):
        raise check.InputTypeError(f"abrasion must be True or False, got {abrasion!r}")
    tip, law, crater = options
    check.choice("tip", tip, TIP_RULES)
    check.choice("law", law, LAWS)
    if scheme != "paper" and tip != "mirror":
        raise ValueError(
            f"tip={tip!r} is a tip rule of scheme='paper'; scheme={scheme!r} has no tip node "
            "(its slopes are mirror-symmetric about the axis) and takes only tip='mirror'"
        )
    if not isinstance(crater, bool):
        raise check.InputTypeError(f"crater must be True or False, got {crater!r}")
    k = abrasion_coefficient(projectile, target, p=p, q=q) if abrasion else 0.0
    inputs = {
        "projectile": projectile,
        "target": target,
        "forcing": forcing,
        "p": p,
        "q": q,
        "friction": mu,
    }
    inputs.update(tip=tip, law=law, crater=crater)
    model = Model(
        k,
        q,
        forcing.A,
        forcing.B,
        forcing.C,
        mu,
        tip=TIP_RULES.index(tip),
        law=LAWS.index(law),
        intact=intact_integrals(projectile, mu)
        if law != "paper"
        else Model._field_defaults["intact"],
    )
    method = SCHEME_CLASSES[scheme](
        projectile, numerics.nodes, forcing, mu, float(np.max(v0)), law=LAWS.index(law)
    )
    nose0 = method.nose_initial
    results = []
    for vs in v0:
        if crater:
            slope = crater_slope(projectile, forcing, float(vs), mu)[0]
            model = model._replace(
                crater_depth=CRATER_RADII * projectile.radius, crater_slope=slope
            )
        dt = _time_step(method, numerics.dt, projectile, forcing, float(vs))
        control = Control(
            dt,
            numerics.cfl,
            numerics.t_max,
            numerics.max_steps,
            numerics.integrator == "midpoint",
            record,
            MASS_ROUNDING * projectile.mass,
        )
        hist, steps, reason, nose = method.run(model, control, float(vs))
        t, z, v, a, m = hist.T.copy()
        recession = nose.front - nose0.front
        valid = bool(
            REASONS[reason] == "stopped"
            and nose.valid
            and np.isfinite(z[-1])
            and np.all(np.diff(v) <= 0.0)
            and np.all(np.diff(m) <= MASS_ROUNDING * projectile.mass)
        )
        results.append(
            Result(
                velocity=float(vs),
                depth=float(z[-1]),
                mass_loss=float(1.0 - m[-1] / projectile.mass),
                reason=REASONS[reason],
                valid=valid,
                tip_depth=float(z[-1] - recession),
                tip_recession=float(recession),
                t=t,
                z=z,
                v=v,
                a=a,
                m=m,
                nose=nose,
                nose_initial=nose0,
                scheme=scheme,
                abrasion=abrasion,
                steps=int(steps),
                numerics=numerics,
                inputs=inputs,
            )
        )
    return results
