"""Symbolic rederivation of the paper's Eqs. (3)-(7) and (13), and the exact integral of Eq. (4).

Every step is a :class:`Step`: the expression obtained here (``derived``), the one printed in the
paper (``paper``) and ``residual``, what sympy reduces ``derived - paper`` to (0 when the step
holds).
The book's chapter "Rederivation of Eqs. (3)-(7)" prints :meth:`Step.report` for each of them.

Notation (all symbols positive reals unless said otherwise):

``K = Moh rho_t / (2 Y_p)`` (s^2/m^2)
    The hardness group of Eq. (2); ``x = p (K V^2)^q`` is Eq. (2)'s mass loss at velocity V.
``F_z = m dV_z/dt``
    The signed axial force on the projectile (negative while it decelerates). The resisting force
    is ``-F_z = integral of sigma_n (sin theta + mu cos theta) dA`` over the nose (Eq. (5)).

The module also checks the units of Eqs. (1) and (2) with :mod:`sympy.physics.units`
(:func:`units_check`).
"""

from __future__ import annotations

from dataclasses import dataclass
from types import SimpleNamespace

import sympy as sp
from sympy.physics import units as u
from sympy.physics.units.systems.si import dimsys_SI

__all__ = [
    "S",
    "Step",
    "all_steps",
    "consistent_eq3_step",
    "dimension_text",
    "eq4_steps",
    "eq5_step",
    "eq7_step",
    "eq13_step",
    "exact_integral",
    "exact_step",
    "expansion_step",
    "expansion_terms",
    "ogive_projected_area_step",
    "reduce",
    "units_check",
]

_pos = {"positive": True}

#: The symbols of the derivation (sympy), shared by every step.
S = SimpleNamespace(
    t=sp.Symbol("t", real=True),
    m=sp.Symbol("m", **_pos),
    m0=sp.Symbol("m_0", **_pos),
    p=sp.Symbol("p", **_pos),
    q=sp.Symbol("q", **_pos),
    Moh=sp.Symbol("Moh", **_pos),
    rho_t=sp.Symbol("rho_t", **_pos),
    rho_p=sp.Symbol("rho_p", **_pos),
    Y_p=sp.Symbol("Y_p", **_pos),
    mu=sp.Symbol("mu", nonnegative=True),
    theta=sp.Symbol("theta", real=True),
    sigma_n=sp.Symbol("sigma_n", **_pos),
    dA=sp.Symbol("dA", **_pos),
    V_z=sp.Symbol("V_z", **_pos),
    V_s=sp.Symbol("V_s", **_pos),
    V=sp.Symbol("V", **_pos),
    V_n=sp.Symbol("V_n", real=True),
    V_t=sp.Symbol("V_t", real=True),
    F_z=sp.Symbol("F_z", real=True),
    v_a=sp.Symbol("v_a", real=True),
    x=sp.Symbol("x", **_pos),
    Vt=sp.Function("V", **_pos)(sp.Symbol("t", real=True)),  # V_z(t)
    mfun=sp.Function("m", **_pos),
)
S.K = S.Moh * S.rho_t / (2 * S.Y_p)


def reduce(expr) -> sp.Expr:
    """What sympy reduces ``expr`` to: powers of products expanded (bases positive), simplified."""
    expr = sp.expand_power_base(sp.expand(expr), force=True)
    return sp.simplify(sp.powsimp(expr, force=True))


@dataclass(frozen=True)
class Step:
    """One step of the derivation.

    Attributes
    ----------
    name : str
        E.g. ``"Eq. (4), first equality"``.
    derived : sympy.Expr
        The expression obtained by the step.
    paper : sympy.Expr
        The expression printed in the paper (or the known closed form).
    how : str
        One line: what was done.
    """

    name: str
    derived: sp.Expr
    paper: sp.Expr
    how: str

    @property
    def residual(self) -> sp.Expr:
        """``derived - paper`` as reduced by :func:`reduce`."""
        return reduce(self.derived - self.paper)

    @property
    def holds(self) -> bool:
        """True if the residual is exactly 0."""
        return self.residual == 0

    def report(self) -> str:
        """One line: ``"<name>: lhs - rhs simplifies to <residual>"``."""
        return f"{self.name}: lhs - rhs simplifies to {sp.sstr(self.residual)}"


def eq4_steps() -> tuple[Step, Step]:
    """Eq. (3) differentiated in time gives Eq. (4).

    Eq. (3): the mass still to be lost from time t on is ``Delta m = m p (K V_z(t)^2)^q``. Over dt,
    with m held at its current value, the change of Delta m is the mass removed:
    ``dm/dt = m p d(K V_z^2)^q/dt``. First equality of Eq. (4): ``m p K^q 2q V_z^(2q-1) dV_z/dt``;
    second, with Newton's law ``m dV_z/dt = F_z``: ``2pq K^q V_z^(2q-1) F_z``.

    Returns
    -------
    (Step, Step)
        The first and the second equality of Eq. (4).
    """
    V, t, m = S.Vt, S.t, S.m
    removed = m * S.p * (S.K * V**2) ** S.q  # Eq. (3), Delta m at time t
    rate = sp.diff(removed, t)
    first = Step(
        "Eq. (4), first equality",
        rate,
        m * S.p * S.K**S.q * 2 * S.q * V ** (2 * S.q - 1) * sp.diff(V, t),
        "d/dt of Eq. (3) at fixed m",
    )
    newton = rate.subs(sp.diff(V, t), S.F_z / m)  # m dV_z/dt = F_z
    second = Step(
        "Eq. (4), second equality",
        newton,
        2 * S.p * S.q * S.K**S.q * V ** (2 * S.q - 1) * S.F_z,
        "m dV_z/dt = F_z substituted",
    )
    return first, second


def eq5_step() -> Step:
    """Eq. (5): Eq. (4) applied to the axial force of one surface element dA.

    The element's axial force is ``dF_z = -(sigma_n sin theta + mu sigma_n cos theta) dA`` (the
    normal stress and the friction both push against the motion), so
    ``F_z = -integral sigma_n (sin theta + mu cos theta) dA``; Eq. (4) per element gives Eq. (5).
    """
    dFz = -(S.sigma_n * sp.sin(S.theta) + S.mu * S.sigma_n * sp.cos(S.theta)) * S.dA
    _, second = eq4_steps()
    element = second.paper.subs(S.F_z, dFz).subs(S.Vt, S.V_z)
    paper = (
        -2
        * S.p
        * S.q
        * S.K**S.q
        * S.V_z ** (2 * S.q - 1)
        * (S.sigma_n * sp.sin(S.theta) + S.mu * S.sigma_n * sp.cos(S.theta))
        * S.dA
    )
    return Step(
        "Eq. (5)",
        element,
        paper,
        "Eq. (4) with F_z -> dF_z = -sigma_n (sin theta + mu cos theta) dA",
    )


def ogive_projected_area_step(crh=None) -> Step:
    """Geometry behind Eqs. (5) and (19): the integral of sin(theta) dA over an ogive is pi a^2.

    With the nose profile r(h) (h from the tip, tan theta = dr/dh) and dA = 2 pi r ds,
    ``sin theta dA = 2 pi r dr`` (the projected ring), so a uniform sigma_n with mu = 0 gives
    ``F_z = -sigma_n pi a^2``; Eq. (19) is this ring area, pi (r_{j+1}^2 - r_j^2), per segment.

    Parameters
    ----------
    crh : number, optional
        Caliber radius head psi (> 1/2); symbolic if omitted.
    """
    a, h, e = sp.Symbol("a", **_pos), sp.Symbol("h", **_pos), sp.Symbol("epsilon", **_pos)
    psi = sp.Rational(1, 2) + e if crh is None else sp.nsimplify(crh)
    s = 2 * psi * a  # ogive radius, psi calibers
    length = a * sp.sqrt(4 * psi - 1)  # nose length
    r = sp.sqrt(s**2 - (length - h) ** 2) - (s - a)  # r(h), r(0) = 0, r(length) = a
    slope = sp.diff(r, h)  # tan theta
    sin_dA = slope / sp.sqrt(1 + slope**2) * 2 * sp.pi * r * sp.sqrt(1 + slope**2)  # per dh
    ring = sp.pi * r**2  # its antiderivative
    if reduce(sin_dA - sp.diff(ring, h)) != 0:  # pragma: no cover - a sympy failure
        raise ArithmeticError("sin(theta) dA is not d(pi r^2)")
    area = ring.subs(h, length) - ring.subs(h, 0)
    label = "psi" if crh is None else f"{crh:g}"
    return Step(
        f"Projected area of a CRH-{label} ogive",
        area,
        sp.pi * a**2,
        "sin theta dA = 2 pi r dr = d(pi r^2), integrated from the tip to the shank",
    )


def eq7_step() -> Step:
    """Eqs. (5) and (6) combined give the abrasion velocity, Eq. (7).

    Eq. (6): ``d(dm/dt) = -rho_p v_a dA``; equated with Eq. (5) and solved for v_a.
    """
    eq5 = eq5_step().paper
    va = sp.solve(sp.Eq(-S.rho_p * S.v_a * S.dA, eq5), S.v_a)[0]
    paper = (
        2
        * S.p
        * S.q
        / S.rho_p
        * S.K**S.q
        * S.V_z ** (2 * S.q - 1)
        * S.sigma_n
        * (sp.sin(S.theta) + S.mu * sp.cos(S.theta))
    )
    return Step("Eq. (7)", va, paper, "Eq. (5) = Eq. (6), solved for v_a")


def eq13_step() -> Step:
    """Eq. (13) is Eq. (7) with sin theta = V_n/V_z and cos theta = V_t/V_z (Eqs. (11), (12)).

    The power of V_z drops from 2q-1 to 2q-2: one V_z goes into V_n and V_t.
    """
    va = eq7_step().paper.subs({sp.sin(S.theta): S.V_n / S.V_z, sp.cos(S.theta): S.V_t / S.V_z})
    paper = (
        2
        * S.p
        * S.q
        / S.rho_p
        * S.K**S.q
        * S.V_z ** (2 * S.q - 2)
        * S.sigma_n
        * (S.V_n + S.mu * S.V_t)
    )
    return Step("Eq. (13)", va, paper, "sin theta = V_n/V_z, cos theta = V_t/V_z in Eq. (7)")


def exact_integral() -> sp.Expr:
    """The final mass ratio m_f/m0 from Eq. (4), solved exactly with sympy.

    Eq. (4) with F_z = m dV_z/dt is the separable ODE ``dm/dV = 2pq K^q V^(2q-1) m`` with
    m(V_s) = m0; its solution at V -> 0 is ``m0 exp(-p K^q V_s^(2q))``.

    Returns
    -------
    sympy.Expr
        m_f/m0 as a function of the symbols of :data:`S`.
    """
    V, m = S.V, S.mfun
    ode = sp.Eq(m(V).diff(V), 2 * S.p * S.q * S.K**S.q * V ** (2 * S.q - 1) * m(V))
    sol = sp.dsolve(ode, m(V), ics={m(S.V_s): S.m0})
    return sp.limit(sol.rhs, V, 0, "+") / S.m0


def exact_step() -> Step:
    """The exact integral of Eq. (4): dm/m0 = 1 - exp(-p (Moh rho_t V_s^2/(2 Y_p))^q)."""
    return Step(
        "Exact integral of Eq. (4)",
        1 - exact_integral(),
        1 - sp.exp(-S.p * (S.K * S.V_s**2) ** S.q),
        "dsolve of dm/dV = 2pq K^q V^(2q-1) m, m(V_s) = m0, V -> 0",
    )


def expansion_step(order: int = 2) -> Step:
    """Eq. (2) is the first-order expansion of the exact law in x = p (K V_s^2)^q.

    Parameters
    ----------
    order : int
        Number of terms of the series of 1 - exp(-x) kept (2 keeps x - x^2/2).

    Returns
    -------
    Step
        ``derived``: the series truncated after x (order 1); ``paper``: Eq. (2), x.
        The kept terms up to ``order`` are in :func:`expansion_terms`.
    """
    series = sp.series(1 - sp.exp(-S.x), S.x, 0, 2).removeO()
    return Step(
        "Eq. (2) as the first-order expansion of the exact law",
        series,
        S.x,
        "series of 1 - exp(-x) about x = 0, O(x^2) dropped",
    )


def expansion_terms(order: int = 3) -> sp.Expr:
    """The series of 1 - exp(-x) about x = 0 up to x^(order-1), without the O() term."""
    return sp.series(1 - sp.exp(-S.x), S.x, 0, order).removeO()


def consistent_eq3_step() -> Step:
    """If Eq. (3) held exactly at every instant, integration would give Eq. (2) exactly.

    ``m(t) (1 - p (K V_z^2)^q) = m_f`` for all t gives the ODE
    ``dm/dV = 2pq K^q V^(2q-1) m / (1 - p K^q V^(2q))``: Eq. (4) times 1/(1 - x), a factor Eq. (4)
    drops (it holds m fixed in the derivative). Its solution is m_f/m0 = 1 - x, Eq. (2).
    """
    V, m = S.V, S.mfun
    ode = sp.Eq(
        m(V).diff(V),
        2
        * S.p
        * S.q
        * S.K**S.q
        * V ** (2 * S.q - 1)
        * m(V)
        / (1 - S.p * S.K**S.q * V ** (2 * S.q)),
    )
    sol = sp.dsolve(ode, m(V), ics={m(S.V_s): S.m0})
    return Step(
        "Eq. (3) held at every instant",
        1 - sp.limit(sol.rhs, V, 0, "+") / S.m0,
        S.p * (S.K * S.V_s**2) ** S.q,
        "dsolve with the factor 1/(1 - x) kept",
    )


def all_steps(crh: float = 3.0) -> list[Step]:
    """Every step, in the order of the book's chapter."""
    return [
        *eq4_steps(),
        eq5_step(),
        ogive_projected_area_step(crh),
        eq7_step(),
        eq13_step(),
        exact_step(),
        expansion_step(),
        consistent_eq3_step(),
    ]


# --------------------------------------------------------------------------------------------
# units of Eqs. (1) and (2)


def dimension_text(dimension) -> str:
    """A sympy Dimension in SI base dimensions as text (``"length^-2 time^2"``, ``"1"`` if none)."""
    deps = dimsys_SI.get_dimensional_dependencies(dimension)
    if not deps:
        return "1"
    named = sorted((str(k.name), v) for k, v in deps.items())
    return " ".join(f"{name}^{sp.sstr(v)}" for name, v in named)


def units_check(
    c0_paper: float, velocity: float, mohs: float, target_density: float, projectile_yield: float
) -> dict:
    """Check the units of Eq. (1)'s c0 and Eq. (2)'s group with :mod:`sympy.physics.units`.

    Parameters
    ----------
    c0_paper : float
        c0 as printed in the paper, read in s^2/km^2 (0.13 for case 3, 0.067 for case 5).
    velocity : float
        A striking velocity Vs in m/s.
    mohs : float
        Mohs hardness of the aggregate.
    target_density : float
        rho_t in kg/m^3.
    projectile_yield : float
        Y_p in Pa.

    Returns
    -------
    dict
        ``c0_dimension`` (text, from dm/m0 = c0 Vs^2/2 being dimensionless: length^-2 time^2),
        ``group_dimension`` (text, ``"1"``), ``group_dimensionless`` (bool),
        ``c0_si`` (c0 converted to s^2/m^2, float), ``eq1`` (c0 Vs^2/2 with the converted units, a
        pure number), ``eq1_misread`` (the same with c0 taken as s^2/m^2, what a reading without
        unit gives), ``group`` (Moh rho_t Vs^2/(2 Y_p), a pure number) and ``leftover_units`` (the
        units left in the two numbers after conversion to kg, m, s: ``"none"``).
    """
    from sympy.physics.units.definitions.dimension_definitions import length, mass, pressure
    from sympy.physics.units.definitions.dimension_definitions import velocity as vel

    c0_dim = 1 / vel**2  # dm/m0 = c0 Vs^2 / 2 is a number
    group_dim = mass / length**3 * vel**2 / pressure  # rho_t Vs^2 / Y_p
    c0 = sp.nsimplify(c0_paper) * u.second**2 / u.kilometer**2
    c0_si = u.convert_to(c0, [u.meter, u.second])
    vs = sp.nsimplify(velocity) * u.meter / u.second
    eq1 = u.convert_to(c0 * vs**2 / 2, [u.kilogram, u.meter, u.second])
    misread = u.convert_to(
        sp.nsimplify(c0_paper) * u.second**2 / u.meter**2 * vs**2 / 2,
        [u.kilogram, u.meter, u.second],
    )
    group = u.convert_to(
        sp.nsimplify(mohs)
        * sp.nsimplify(target_density)
        * u.kilogram
        / u.meter**3
        * vs**2
        / (2 * sp.nsimplify(projectile_yield) * u.pascal),
        [u.kilogram, u.meter, u.second],
    )
    leftover = [
        n for n, e in (("eq1", eq1), ("group", group), ("misread", misread)) if e.atoms(u.Quantity)
    ]
    return {
        "c0_dimension": dimension_text(c0_dim),
        "group_dimension": dimension_text(group_dim),
        "group_dimensionless": bool(dimsys_SI.is_dimensionless(group_dim)),
        "c0_si": float(c0_si / (u.second**2 / u.meter**2)),
        "eq1": float(eq1),
        "eq1_misread": float(misread),
        "group": float(group),
        "leftover_units": ", ".join(leftover) if leftover else "none",
    }
