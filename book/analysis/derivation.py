"""Symbolic rederivation of the paper's Eqs. (3)-(7) and (13), and the exact integral of Eq. (4).

Notation (all symbols positive reals unless said otherwise): ``K = Moh rho_t / (2 Y_p)`` (s^2/m^2)
is the hardness group of Eq. (2), ``x = p (K V^2)^q`` Eq. (2)'s mass loss at velocity V;
``F_z = m dV_z/dt`` is the signed axial force on the projectile (negative while it decelerates),
the resisting force ``-F_z`` the integral of ``sigma_n (sin theta + mu cos theta) dA`` over the
nose (Eq. (5)).
"""

from __future__ import annotations

from dataclasses import dataclass
from types import SimpleNamespace

import sympy as sp
from sympy.physics import units as u
from sympy.physics.units.definitions.dimension_definitions import length, mass, pressure
from sympy.physics.units.definitions.dimension_definitions import velocity as _velocity
from sympy.physics.units.systems.si import dimsys_SI

_POSITIVE = sp.symbols("m m_0 p q Moh rho_t rho_p Y_p sigma_n dA V_z V_s V x", positive=True)
_REAL = sp.symbols("t theta V_n V_t F_z v_a", real=True)
#: The symbols of the derivation (sympy), shared by every step: ``S.m_0``, ``S.rho_t``, ...
S = SimpleNamespace(**{str(s): s for s in _POSITIVE + _REAL}, mu=sp.Symbol("mu", nonnegative=True))
S.Vt = sp.Function("V", positive=True)(S.t)  # V_z(t)
S.mfun = sp.Function("m", positive=True)
S.K = S.Moh * S.rho_t / (2 * S.Y_p)
_RATE = 2 * S.p * S.q * S.K**S.q  # the factor 2pq K^q of Eqs. (4)-(7) and (13)


def reduce(expr) -> sp.Expr:
    """What sympy reduces ``expr`` to: powers of products expanded (bases positive), simplified."""
    expr = sp.expand_power_base(sp.expand(expr), force=True)
    return sp.simplify(sp.powsimp(expr, force=True))


@dataclass(frozen=True)
class Step:
    """One step: the expression it obtains (``derived``) and the paper's (or the closed form)."""

    name: str
    derived: sp.Expr
    paper: sp.Expr

    @property
    def residual(self) -> sp.Expr:
        return reduce(self.derived - self.paper)

    @property
    def holds(self) -> bool:
        return self.residual == 0

    def report(self) -> str:
        return f"{self.name}: lhs - rhs simplifies to {sp.sstr(self.residual)}"


def eq4_steps() -> tuple[Step, Step]:
    """Eq. (3) differentiated in time gives Eq. (4): its first and its second equality.

    Eq. (3): the mass still to be lost from time t on is ``Delta m = m p (K V_z(t)^2)^q``. Over dt,
    with m held at its current value, the change of Delta m is the mass removed:
    ``dm/dt = m p d(K V_z^2)^q/dt``. First equality of Eq. (4): ``m p K^q 2q V_z^(2q-1) dV_z/dt``;
    second, with Newton's law ``m dV_z/dt = F_z``: ``2pq K^q V_z^(2q-1) F_z``.
    """
    V, t, m = S.Vt, S.t, S.m
    rate = sp.diff(m * S.p * (S.K * V**2) ** S.q, t)  # d/dt of Eq. (3) at fixed m
    first = m * S.p * S.K**S.q * 2 * S.q * V ** (2 * S.q - 1) * sp.diff(V, t)
    newton = rate.subs(sp.diff(V, t), S.F_z / m)  # m dV_z/dt = F_z
    return (
        Step("Eq. (4), first equality", rate, first),
        Step("Eq. (4), second equality", newton, _RATE * V ** (2 * S.q - 1) * S.F_z),
    )


def eq5_step() -> Step:
    """Eq. (5): Eq. (4) applied to the axial force of one surface element dA.

    The element's axial force is ``dF_z = -(sigma_n sin theta + mu sigma_n cos theta) dA`` (the
    normal stress and the friction both push against the motion), so
    ``F_z = -integral sigma_n (sin theta + mu cos theta) dA``; Eq. (4) per element gives Eq. (5).
    """
    stress = S.sigma_n * sp.sin(S.theta) + S.mu * S.sigma_n * sp.cos(S.theta)
    element = eq4_steps()[1].paper.subs(S.F_z, -stress * S.dA).subs(S.Vt, S.V_z)
    return Step("Eq. (5)", element, -_RATE * S.V_z ** (2 * S.q - 1) * stress * S.dA)


def ogive_projected_area_step(crh=None) -> Step:
    """Geometry behind Eqs. (5) and (19): the integral of sin(theta) dA over an ogive is pi a^2.

    With the nose profile r(h) (h from the tip, tan theta = dr/dh) and dA = 2 pi r ds,
    ``sin theta dA = 2 pi r dr`` (the projected ring), so a uniform sigma_n with mu = 0 gives
    ``F_z = -sigma_n pi a^2``; Eq. (19) is this ring area, pi (r_{j+1}^2 - r_j^2), per segment.
    ``crh``: the caliber radius head psi (> 1/2), symbolic if omitted.
    """
    a, h, e = sp.symbols("a h epsilon", positive=True)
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
    return Step(f"Projected area of a CRH-{label} ogive", area, sp.pi * a**2)


def eq7_step() -> Step:
    """Eqs. (5) and (6) combined give the abrasion velocity, Eq. (7).

    Eq. (6): ``d(dm/dt) = -rho_p v_a dA``; equated with Eq. (5) and solved for v_a.
    """
    va = sp.solve(sp.Eq(-S.rho_p * S.v_a * S.dA, eq5_step().paper), S.v_a)[0]
    wear = S.sigma_n * (sp.sin(S.theta) + S.mu * sp.cos(S.theta))
    return Step("Eq. (7)", va, _RATE / S.rho_p * S.V_z ** (2 * S.q - 1) * wear)


def eq13_step() -> Step:
    """Eq. (13) is Eq. (7) with sin theta = V_n/V_z and cos theta = V_t/V_z (Eqs. (11), (12)).

    The power of V_z drops from 2q-1 to 2q-2: one V_z goes into V_n and V_t.
    """
    va = eq7_step().paper.subs({sp.sin(S.theta): S.V_n / S.V_z, sp.cos(S.theta): S.V_t / S.V_z})
    paper = _RATE / S.rho_p * S.V_z ** (2 * S.q - 2) * S.sigma_n * (S.V_n + S.mu * S.V_t)
    return Step("Eq. (13)", va, paper)


def exact_integral(factor=1) -> sp.Expr:
    """The final mass ratio m_f/m0 from Eq. (4), solved exactly with sympy (dsolve).

    Eq. (4) with F_z = m dV_z/dt is the separable ODE ``dm/dV = 2pq K^q V^(2q-1) m factor`` with
    m(V_s) = m0; with ``factor`` 1 its solution at V -> 0 is ``m0 exp(-p K^q V_s^(2q))``.
    """
    V, m = S.V, S.mfun
    ode = sp.Eq(m(V).diff(V), _RATE * V ** (2 * S.q - 1) * m(V) * factor)
    sol = sp.dsolve(ode, m(V), ics={m(S.V_s): S.m_0})
    return sp.limit(sol.rhs, V, 0, "+") / S.m_0


def exact_step() -> Step:
    exact = 1 - sp.exp(-S.p * (S.K * S.V_s**2) ** S.q)
    return Step("Exact integral of Eq. (4)", 1 - exact_integral(), exact)


def expansion_step() -> Step:
    return Step("Eq. (2) as the first-order expansion of the exact law", expansion_terms(2), S.x)


def expansion_terms(order: int = 3) -> sp.Expr:
    """The series of 1 - exp(-x) about x = 0 up to x^(order-1), without the O() term."""
    return sp.series(1 - sp.exp(-S.x), S.x, 0, order).removeO()


def consistent_eq3_step() -> Step:
    """If Eq. (3) held exactly at every instant, integration would give Eq. (2) exactly.

    ``m(t) (1 - p (K V_z^2)^q) = m_f`` for all t gives the ODE
    ``dm/dV = 2pq K^q V^(2q-1) m / (1 - p K^q V^(2q))``: Eq. (4) times 1/(1 - x), a factor Eq. (4)
    drops (it holds m fixed in the derivative). Its solution is m_f/m0 = 1 - x, Eq. (2).
    """
    ratio = exact_integral(1 / (1 - S.p * S.K**S.q * S.V ** (2 * S.q)))
    return Step("Eq. (3) held at every instant", 1 - ratio, S.p * (S.K * S.V_s**2) ** S.q)


def all_steps() -> list[Step]:
    """Every step, in the order of the book's chapter."""
    steps = [eq5_step(), ogive_projected_area_step(3.0), eq7_step(), eq13_step(), exact_step()]
    return [*eq4_steps(), *steps, expansion_step(), consistent_eq3_step()]


def dimension_text(dim) -> str:
    """A sympy Dimension in SI base dimensions as text (``"length^-2 time^2"``, ``"1"`` if none)."""
    deps = sorted((str(k.name), v) for k, v in dimsys_SI.get_dimensional_dependencies(dim).items())
    return " ".join(f"{name}^{sp.sstr(v)}" for name, v in deps) or "1"


def units_check(
    c0_paper: float, velocity: float, mohs: float, target_density: float, projectile_yield: float
) -> dict:
    """Check the units of Eq. (1)'s c0 and Eq. (2)'s group with :mod:`sympy.physics.units`.

    ``c0_paper``: c0 as printed in the paper, read in s^2/km^2 (0.13 for case 3, 0.067 for case 5);
    ``velocity`` Vs in m/s, ``target_density`` rho_t in kg/m^3, ``projectile_yield`` Y_p in Pa.
    ``c0_si`` is in s^2/m^2; ``eq1_misread`` is c0 Vs^2/2 with c0 taken as s^2/m^2 (as a reading
    without unit gives); ``leftover_units``: units left after conversion to kg, m, s.
    """
    group_dim = mass / length**3 * _velocity**2 / pressure  # rho_t Vs^2 / Y_p

    def si(expr):
        return u.convert_to(expr, [u.kilogram, u.meter, u.second])

    c0 = sp.nsimplify(c0_paper) * u.second**2 / u.kilometer**2
    vs = sp.nsimplify(velocity) * u.meter / u.second
    eq1 = si(c0 * vs**2 / 2)
    misread = si(sp.nsimplify(c0_paper) * u.second**2 / u.meter**2 * vs**2 / 2)
    rho_t = sp.nsimplify(target_density) * u.kilogram / u.meter**3
    group = si(sp.nsimplify(mohs) * rho_t * vs**2 / (2 * sp.nsimplify(projectile_yield) * u.pascal))
    numbers = {"eq1": eq1, "group": group, "misread": misread}
    leftover = [name for name, e in numbers.items() if e.atoms(u.Quantity)]
    return {
        "c0_dimension": dimension_text(1 / _velocity**2),  # dm/m0 = c0 Vs^2 / 2 is a number
        "group_dimension": dimension_text(group_dim),
        "group_dimensionless": bool(dimsys_SI.is_dimensionless(group_dim)),
        "c0_si": float(u.convert_to(c0, [u.meter, u.second]) / (u.second**2 / u.meter**2)),
        "eq1": float(eq1),
        "eq1_misread": float(misread),
        "group": float(group),
        "leftover_units": ", ".join(leftover) or "none",
    }
