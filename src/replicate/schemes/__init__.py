"""The schemes that integrate the procedure, one module each, registered by name.

In the style of :func:`scipy.integrate.solve_ivp`'s methods: each entry of :data:`SCHEMES` is a
class with the same interface, and :func:`replicate.simulate` picks one with ``scheme=``.

``Scheme(projectile, nodes, forcing, friction, v_max)``
    Prepares the body of the kernel (grid or contour) once for a batch of striking velocities
    up to ``v_max`` (m/s); its ``nose_initial`` is the intact :class:`replicate.Nose`.
``scheme.run(model, control, v0)``
    Runs the compiled kernel for one striking velocity ``v0`` (m/s) with the records
    :class:`replicate.stepping.Model` and :class:`replicate.stepping.Control`; returns the
    history rows (t, z, v, deceleration, m), the number of steps, the reason code and the final
    :class:`replicate.Nose`.
``Scheme.default_dt``, ``Scheme.dt_fraction``
    The default largest time step in s and the largest as a fraction of the rigid penetration
    time (:func:`replicate.rigid_duration`).

``"godunov"`` (:mod:`replicate.schemes.godunov`) is the default; ``"paper"``
(:mod:`replicate.schemes.paper`) is the paper's node scheme.
"""

from . import godunov, paper

SCHEMES = {"godunov": godunov.Scheme, "paper": paper.Scheme}
