"""The numerical procedure, Eqs. (8)-(22): :func:`simulate` (one striking velocity) and
:func:`sweep` (many, batched) run one of the schemes of :mod:`replicate.schemes`. Every array is
SI: m, kg, s, m/s, Pa.
"""

from __future__ import annotations

import inspect
from dataclasses import asdict, dataclass, field, is_dataclass

import numpy as np
import pandas as pd

from . import _validate as check
from .abrasion import velocity_power
from .cases import Case
from .closed_form import CRATER_RADII, crater_exit_velocity, rigid_duration
from .contour import Nose
from .forcing import Forcing, intact_force, intact_integrals
from .geometry import Projectile
from .laws import P_PAPER, Q_PAPER, abrasion_coefficient, check_pq, velocities
from .schemes import SCHEMES as SCHEME_CLASSES
from .schemes import Scheme
from .schemes.godunov import load_slope_bound
from .stepping import MESSAGES, STOPPED, Control, Model
from .target import Target

SCHEMES = tuple(SCHEME_CLASSES)
#: The paper scheme's tip rules (its option ``tip``, :mod:`replicate.schemes.paper`).
TIP_RULES = SCHEME_CLASSES["paper"].options["tip"]
#: Wear laws, indexed by :data:`replicate.abrasion.PAPER` and ``SLIDING``: Eq. (7), or recession
#: proportional to the sliding work (:mod:`replicate.abrasion`).
LAWS = ("paper", "sliding")
#: The load: Eq. (17) at Vn = Vz sin(theta), or sin(theta) bounded by :func:`false_nose_sin`.
LOADS = ("paper", "false-nose")
#: Why a run ended, indexed by the kernels' codes (:data:`replicate.stepping.MESSAGES`).
REASONS = tuple(MESSAGES[code][0] for code in sorted(MESSAGES))
#: Mass may rise by this fraction of m0 within a run (floating-point rounding of the sums).
MASS_ROUNDING = 1e-12
#: Default largest time step per scheme in s (see :class:`Numerics`).
DEFAULT_DT = {name: method.default_dt for name, method in SCHEME_CLASSES.items()}
#: Bounded work: the most cells on the nose, the most node-steps one run may be expected to take
#: (estimated up front from dt, the CFL condition and the rigid penetration time; 10-30 s on one
#: core) and the most striking velocities in one :func:`sweep`.
MAX_NODES, MAX_WORK, MAX_RUNS = 4096, 2e9, 10_000
#: A valid run of a first-order integrator (the paper scheme, "euler") with fewer steps than
#: this carries a warning: its depth error, about 1-2/steps, may exceed the book's 0.1 %.
FIRST_ORDER_MIN_STEPS = 2000


@dataclass(frozen=True)
class Numerics:
    """Numerical parameters of the procedure, shared by the schemes.

    ``dt``: largest time step in s, at most the scheme's ``dt_fraction`` of the rigid
    penetration time (None: the scheme's :data:`DEFAULT_DT` capped there; the default scheme
    also keeps its CFL number below ``cfl``); ``nodes``: cells on the nose (radial cells or
    contour segments), 4 to :data:`MAX_NODES`; ``t_max``: time limit in s; ``max_steps``: step
    limit, below 2**63. With the defaults the default scheme is within 0.1 % of the refined
    solution for the paper's cases at 200-1500 m/s (the book's convergence study).
    """

    dt: float | None = None
    nodes: int = 128
    t_max: float = 0.1
    max_steps: int = 2_000_000

    def __post_init__(self):
        if self.dt is not None:
            object.__setattr__(self, "dt", check.finite("dt", self.dt, gt=0, unit="s"))
        object.__setattr__(self, "nodes", check.integer("nodes", self.nodes, ge=4))
        if self.nodes > MAX_NODES:
            raise ValueError(
                f"nodes must be at most {MAX_NODES}, got {self.nodes}: the cost grows as nodes^2 "
                f"(about {(self.nodes / 128) ** 2:.3g} times the default run)"
            )
        object.__setattr__(self, "t_max", check.finite("t_max", self.t_max, gt=0, unit="s"))
        steps = check.integer("max_steps", self.max_steps, ge=1, le=2**63 - 1)  # an int64
        object.__setattr__(self, "max_steps", steps)


@dataclass(frozen=True)
class Result:
    """Outcome of one penetration: final values, time histories and the final nose.

    Attributes
    ----------
    velocity : float
        Striking velocity Vs in m/s.
    depth : float
        Displacement z of the body in m at the end of the run (Eq. (9)): the depth reached by
        the original tip position (any material point of the shank moves as much).
    mass_loss : float
        (m0 - m_final) / m0, a fraction (Eq. (18) for the paper scheme, the grid's volume for
        the default scheme).
    reason : str
        Why the run ended, one of :data:`REASONS` (messages in
        :data:`replicate.stepping.MESSAGES`); only "stopped" (Vz reached 0) can be valid.
    valid : bool
        True only if the run "stopped" with a physical history: velocity and mass never rise
        (mass within :data:`MASS_ROUNDING` m0), the final nose is valid (:attr:`Nose.valid`), the
        depth finite (:func:`sweep` checks the first and last rows). Else its numbers are no
        result.
    tip_depth : float
        Final position in m of the foremost point of nose material, from the target surface:
        ``depth - tip_recession``, what a depth measured to the crater bottom compares with.
    tip_recession : float
        How far in m the foremost point of nose material (:attr:`Nose.front`) moved back from
        the original tip; 0 for rigid runs.
    t, z, v, a, m : ndarray
        Histories of time (s), displacement (m), velocity (m/s), deceleration (m/s^2, positive)
        and mass (kg); with :func:`sweep` only the first and the last rows.
    nose, nose_initial : Nose
        Final and initial contours, r and h in m (h from the original tip towards the tail).
    scheme : str
        The scheme's name.
    abrasion : bool
        Whether the nose abraded (False: the rigid projectile).
    steps : int
        Number of time steps taken.
    numerics : Numerics
        The numerical parameters used.
    inputs : dict
        The model inputs: ``projectile``, ``target``, ``forcing``, ``p``, ``q``, ``friction``,
        ``law``, ``crater``, ``load`` and the scheme's options (its ``settings``).
    warnings : tuple of str
        Why a run may still be inaccurate: a valid first-order run with fewer than
        :data:`FIRST_ORDER_MIN_STEPS` steps, or the scheme's own (:meth:`Scheme.warnings`).
    """

    velocity: float
    depth: float
    mass_loss: float
    reason: str
    valid: bool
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
    warnings: tuple = ()

    @property
    def tip_depth(self) -> float:
        """``depth - tip_recession`` in m (see the class docstring)."""
        return self.depth - self.tip_recession

    @property
    def duration(self) -> float:
        """Time from impact to the end of the run in s."""
        return float(self.t[-1])

    def summary(self) -> dict:
        """The final values, units in the keys (SI): one row of :func:`sweep`."""
        out = {"striking_velocity_m_s": self.velocity, "depth_m": self.depth}
        out |= {"tip_depth_m": self.tip_depth, "tip_recession_m": self.tip_recession}
        out |= {"mass_loss": self.mass_loss, "final_mass_kg": float(self.m[-1])}
        out |= {"nose_length_m": self.nose.length, "duration_s": self.duration}
        return out | {"steps": self.steps, "reason": self.reason, "valid": self.valid}

    def to_dict(self, history: bool = False) -> dict:
        """The run as JSON-serialisable plain values, units in the keys (SI): :meth:`summary`'s
        keys, ``scheme``, ``abrasion``, ``warnings``, ``inputs`` (the model objects as dicts of
        their fields), ``numerics``; with ``history=True`` also the histories and both contours."""

        def plain(value):
            if is_dataclass(value):
                return {_UNITS.get(k, k): plain(v) for k, v in asdict(value).items()}
            return value.item() if isinstance(value, np.generic) else value

        out = self.summary() | {"scheme": self.scheme, "abrasion": self.abrasion}
        out["warnings"] = list(self.warnings)
        out["inputs"] = {k: plain(v) for k, v in self.inputs.items()}
        out["numerics"] = plain(self.numerics)
        if history:
            hist = {"t_s": self.t, "z_m": self.z, "v_m_s": self.v, "a_m_s2": self.a, "m_kg": self.m}
            out["history"] = {key: values.tolist() for key, values in hist.items()}
            for name, nose in (("nose", self.nose), ("nose_initial", self.nose_initial)):
                out[name] = {"r_m": nose.r.tolist(), "h_m": nose.h.tolist()}
        return out


#: Field -> key with its SI unit in :meth:`Result.to_dict`.
_UNITS = {"mass": "mass_kg", "diameter": "diameter_m", "length": "length_m",
          "tip_radius": "tip_radius_m", "yield_strength": "yield_strength_Pa",
          "strength": "strength_Pa", "A": "A_Pa", "B": "B_Pa_s_m", "C": "C_kg_m3", "dt": "dt_s",
          "t_max": "t_max_s", "density": "density_kg_m3"}  # fmt: skip


def simulate(
    projectile: Projectile | Case,
    target: Target | float | None = None,
    velocity: float | None = None,
    *,
    forcing: Forcing | None = None,
    abrasion: bool = True,
    p: float = P_PAPER,
    q: float = Q_PAPER,
    friction: float = 0.0,
    scheme: str | type[Scheme] = "godunov",
    numerics: Numerics | None = None,
    law: str = "paper",
    crater: bool = False,
    load: str = "paper",
    **options,
) -> Result:
    """Run the procedure of Eqs. (8)-(22) for one striking velocity.

    Parameters
    ----------
    projectile : Projectile or Case
        The projectile, or one of the paper's cases (:func:`replicate.case`): then its
        projectile, target and forcing are used, and the call is ``simulate(case, velocity)``.
    target : Target, or float with a Case
        The target (or, after a Case, the striking velocity).
    velocity : float
        Striking velocity Vs in m/s, 0 < Vs <= 5000.
    forcing : Forcing, optional
        Eq. (17) coefficients; default :meth:`Forcing.forrestal` of the target (not allowed
        with a Case, which has its own).
    abrasion : bool
        Abrade the nose (Eq. (13)); False gives the rigid projectile.
    p, q : float
        Constants of Eq. (2), dimensionless.
    friction : float
        Friction coefficient mu, 0 <= mu <= 1 (the paper uses 0).
    scheme : {"godunov", "paper"} or a :class:`replicate.schemes.Scheme` subclass
        How the nose is represented (:mod:`replicate.schemes`).
    numerics : Numerics, optional
        Time step, cells, limits; the defaults if None.
    law : {"paper", "sliding"}
        The local wear law (:data:`LAWS`, :mod:`replicate.abrasion`).
    crater : bool
        Forrestal's entry phase: the resisting force, and with it the nose load, grows as c z
        over the first 4a (:func:`crater_slope`); its rigid limit is
        :func:`replicate.forrestal_depth`.
    load : {"paper", "false-nose"}
        Eq. (17) as printed, or its false-nose bound (:data:`LOADS`, :func:`false_nose_sin`).
    **options
        The scheme's own options: ``tip``, ``junction`` (paper), ``integrator``, ``cfl``
        (godunov; :mod:`replicate.schemes`). An option the scheme does not declare is refused.

    Returns
    -------
    Result
        Check :attr:`Result.valid` before using its numbers.

    Examples
    --------
    Case 3 of the paper at 800 m/s, with the default scheme and then the paper's as printed:

    >>> import replicate
    >>> res = replicate.simulate(replicate.case(3), 800.0)
    >>> res.reason, res.valid
    ('stopped', True)
    >>> print(f"{res.depth:.3f} m, mass loss {res.mass_loss:.3f}")
    0.718 m, mass loss 0.043
    >>> res = replicate.simulate(replicate.case(3), 800.0, scheme="paper")
    >>> print(f"{res.depth:.3f} m, junction radius {res.nose.r[-1] * 1e3:.2f} mm")
    0.762 m, junction radius 9.70 mm

    An option that the scheme does not use is refused:

    >>> replicate.simulate(replicate.case(3), 800.0, tip="one-sided")
    Traceback (most recent call last):
    ...
    replicate._validate.InputTypeError: scheme='godunov' takes no option 'tip' (its options: integrator, cfl)
    """
    return _batch(True, **locals())[0]


def sweep(projectile, target=None, velocities_m_s=None, **kwargs) -> pd.DataFrame:
    """Run the procedure for many striking velocities at once (batched), one row per velocity.

    Parameters as :func:`simulate`'s, ``velocities_m_s`` at most :data:`MAX_RUNS` velocities in
    m/s. The columns are :meth:`Result.summary`'s.
    """
    bound = inspect.signature(simulate).bind(projectile, target, velocities_m_s, **kwargs)
    bound.apply_defaults()
    return pd.DataFrame([r.summary() for r in _batch(False, **bound.arguments)])


def crater_slope(projectile: Projectile, forcing: Forcing, velocity: float, friction: float = 0.0):
    """Forrestal's crater: the slope c in N/m of its force F = c z and the velocity V1 in m/s at 4a.

    The force grows linearly over the crater of depth D = 4a and meets the tunnel force
    F0(V) = A J0 + B V J1 + C V^2 J2 on the intact rigid nose there (c D = F0(V1),
    :func:`replicate.forcing.intact_force`); V1 is :func:`replicate.closed_form.crater_exit_velocity`
    (0 where the projectile stops in the crater). Returns (c, V1); ``velocity`` in m/s.
    """
    j = intact_integrals(projectile, friction)[:3]  # simulate has checked the inputs
    m, depth = projectile.mass, CRATER_RADII * projectile.radius
    # D times each coefficient, then a crater of unit depth: the same equation
    coefficients = (depth * forcing.A * j[0], depth * forcing.B * j[1], depth * forcing.C * j[2])
    v1 = crater_exit_velocity(m, 1.0, *coefficients, velocity)
    return intact_force(forcing, j, v1) / depth, v1


def false_nose_sin(projectile: Projectile) -> float:
    """The bound on sin(theta) of ``load="false-nose"``: l / s of the sharp ogive (dimensionless).

    A blunt nose pushes a false nose of comminuted target ahead of it, assumed no blunter than the
    intact ogive at its point: Eq. (17) at Vn <= V sin(theta_0), theta_0 = arcsin(l / s) (33.6
    degrees at CRH 3). An assumption, not a measured value; 1 (no bound) for CRH 0.5.
    """
    return float(projectile.sharp_nose_length / projectile.ogive_radius)


def _batch(
    record, projectile, target, velocity, forcing, abrasion, p, q, friction, scheme, numerics,
    law, crater, load, options,
) -> list[Result]:  # fmt: skip
    """Validate the inputs once, refuse unbounded work, then run the scheme for each velocity."""
    if isinstance(projectile, Case):
        if velocity is not None:
            raise check.InputTypeError(
                f"with a Case the call is simulate(case, velocity); got a third argument {velocity!r}"
            )
        if forcing is not None:
            raise ValueError(
                "forcing must not be given with a Case, which brings its own (case.forcing); "
                "use simulate(case.projectile, case.target, velocity, forcing=...) to change it"
            )
        c = projectile
        projectile, target, velocity, forcing = c.projectile, c.target, target, c.forcing
    v0 = velocities(velocity, "velocity" if record else "velocities")  # types checked first
    if record and v0.ndim != 0:
        raise ValueError(
            f"velocity must be one number in m/s (use sweep for many), got {velocity!r}"
        )
    if v0.size > MAX_RUNS:
        raise ValueError(
            f"velocities_m_s has {v0.size:,} values, more than {MAX_RUNS:,} runs (split the sweep)"
        )
    v0 = v0.ravel()
    check.instance("projectile", projectile, Projectile)
    check.instance("target", target, Target)
    forcing = Forcing.forrestal(target) if forcing is None else forcing
    check.instance("forcing", forcing, Forcing)
    p, q = check_pq(p, q)
    mu = check.friction(friction)
    if not (isinstance(scheme, type) and issubclass(scheme, Scheme)):
        scheme = SCHEME_CLASSES[check.choice("scheme", scheme, SCHEMES)]
    numerics = check.instance("numerics", Numerics() if numerics is None else numerics, Numerics)
    for name, flag in (("abrasion", abrasion), ("crater", crater)):
        if not isinstance(flag, bool):
            raise check.InputTypeError(f"{name} must be True or False, got {flag!r}")
    k = abrasion_coefficient(projectile, target, p=p, q=q) if abrasion else 0.0
    law_code = LAWS.index(check.choice("law", law, LAWS))
    cap = false_nose_sin(projectile) if check.choice("load", load, LOADS) != "paper" else 1.0
    intact = intact_integrals(projectile, mu) if law_code else Model._field_defaults["intact"]
    model = Model(k, q, forcing.A, forcing.B, forcing.C, mu, law_code, cap, intact)
    method = scheme(projectile, numerics.nodes, forcing, model, float(np.max(v0)), **options)
    inputs = {"projectile": projectile, "target": target, "forcing": forcing, "p": p, "q": q}
    inputs.update(friction=mu, law=law, crater=crater, load=load, **method.settings)
    steps = []  # the largest step in s of each run, all before the first run starts
    for vs in v0.tolist():
        duration = rigid_duration(projectile, forcing, vs)
        limit = method.dt_fraction * duration
        if numerics.dt is not None and numerics.dt > limit:
            raise ValueError(
                f"dt {numerics.dt:g} s is too large for scheme={method.name!r} at {vs:g} m/s: it "
                f"must be at most {method.dt_fraction:g} of the rigid penetration time, "
                f"{limit:.3g} s (or pass dt=None for the scheme's default)"
            )
        steps.append(min(method.default_dt, limit) if numerics.dt is None else numerics.dt)
        step = steps[-1]  # the step the CFL condition allows, for the work estimate
        if "cfl" in method.settings and model.k > 0.0:
            speed = model.k * velocity_power(vs, model.q)
            speed *= load_slope_bound(vs, model.A, model.B, model.C, model.mu)
            step = min(step, method.settings["cfl"] * projectile.radius / numerics.nodes / speed)
        count = min(min(numerics.t_max, duration) / step, numerics.max_steps)
        if count * (numerics.nodes + 1) > MAX_WORK:
            raise ValueError(
                f"the run at {vs:g} m/s would take about {count:.3g} steps of {numerics.nodes + 1} "
                f"nodes ({count * (numerics.nodes + 1):.3g} node-steps, more than {MAX_WORK:.3g}): "
                "raise dt or cfl, or lower nodes, t_max or max_steps"
            )
    first_order = method.name == "paper" or method.settings.get("integrator") == "euler"
    fixed = {"nose_initial": method.nose_initial, "scheme": method.name, "abrasion": abrasion}
    fixed.update(numerics=numerics, inputs=inputs)
    tolerance, results = MASS_ROUNDING * projectile.mass, []
    crater_depth = CRATER_RADII * projectile.radius
    for vs, dt in zip(v0.tolist(), steps):
        if crater:
            slope = crater_slope(projectile, forcing, vs, mu)[0]
            model = model._replace(crater_depth=crater_depth, crater_slope=slope)
        control = Control(dt, numerics.t_max, numerics.max_steps, record, tolerance)
        hist, n, reason, nose = method.run(model, control, vs)
        t, z, v, a, m = hist.T.copy()
        monotone = np.all(np.diff(v) <= 0.0) and np.all(np.diff(m) <= tolerance)  # neither rises
        valid = bool(reason == STOPPED and nose.valid and np.isfinite(z[-1]) and monotone)
        warnings = method.warnings(nose)
        if valid and first_order and n < FIRST_ORDER_MIN_STEPS:
            warnings += (
                f"{method.name} is first order and took only {n} steps (fewer than "
                + f"{FIRST_ORDER_MIN_STEPS}): its error may exceed 0.1 %; use a smaller dt",
            )
        run = {"velocity": vs, "depth": float(z[-1]), "reason": REASONS[reason], "valid": valid}
        run.update(mass_loss=float(1.0 - m[-1] / projectile.mass), steps=int(n), nose=nose)
        run.update(tip_recession=nose.front - method.nose_initial.front, warnings=warnings)
        results.append(Result(t=t, z=z, v=v, a=a, m=m, **run, **fixed))
    return results
