"""From the paper's "few percent" to the admissible solution, step by step (issue 18).

At the fastest test shot of each paper case, the abrasion effect on depth and on the tip depth
(:func:`analysis.headline.abrasion_effect`) against the rigid run of the same scheme, options and
numerics (``abrasion=False``), for each step of :data:`STEPS`: the printed scheme, its junction
repairs, the tip rules, the admissible scheme, its sliding law and, as a bound, the false-nose load.
A step is quoted at the finest of :data:`LEVELS` levels only if :func:`status` is "converged". Its
share (:func:`shares`) is the fraction of the way from the printed scheme's effect to the
admissible one; shares outside [0, 1] are kept (never clipped), so the increments along the ladder
still add up to 1.

Everything is SI (m, s, m/s); effects, shares and load fractions are fractions.
"""

from __future__ import annotations

import multiprocessing
from concurrent.futures import ProcessPoolExecutor
from functools import partial
from typing import NamedTuple

import numpy as np
import pandas as pd
from analysis.headline import abrasion_effect as effect
from analysis.headline import fastest_shot, stable

from replicate.cases import case
from replicate.contour import Nose, volume_and_force
from replicate.convergence import converged, refined_numerics
from replicate.procedure import simulate
from replicate.schemes.paper import node_angles


class Step(NamedTuple):
    """``scheme`` and ``options`` of :func:`replicate.simulate`, the ``parent`` step modified ("" for
    the printed scheme) and the ``role``: "ladder" (from printed to admissible and beyond),
    "check" (a tip rule on the printed junction) or "bound" (the false-nose load)."""

    key: str
    label: str
    scheme: str
    options: dict
    parent: str
    role: str = "ladder"


_LOADED, _ONE_SIDED, _REMESH = {"junction": "loaded"}, {"tip": "one-sided"}, {"tip": "remesh"}
#: The steps, in the ladder's order.
STEPS = (
    Step("printed", "scheme as printed", "paper", {}, ""),
    Step("pinned", "junction pinned", "paper", {"junction": "pinned"}, "printed"),
    Step("loaded", "junction loaded", "paper", _LOADED, "printed"),
    Step("loaded_one_sided", "loaded + one-sided tip", "paper", _LOADED | _ONE_SIDED, "loaded"),
    Step("loaded_remesh", "loaded + remeshed tip", "paper", _LOADED | _REMESH, "loaded"),
    Step("admissible", "admissible scheme", "godunov", {}, "loaded_remesh"),
    Step("sliding", "admissible + sliding law", "godunov", {"law": "sliding"}, "admissible"),
    Step("printed_one_sided", "printed + one-sided tip", "paper", _ONE_SIDED, "printed", "check"),
    Step("printed_remesh", "printed + remeshed tip", "paper", _REMESH, "printed", "check"),
    Step("false_nose", "admissible, false-nose load", "godunov", {"load": "false-nose"},
         "admissible", "bound"),
)  # fmt: skip
STEP = {s.key: s for s in STEPS}
#: The paper cases.
CASES = (3, 5)
#: Numerics levels 0, 1, 2 (128, 256, 512 cells; :func:`level_numerics`). The paper scheme's
#: finest level runs in about 0.5 s at the test shots (measured), 1024 cells four times longer.
LEVELS = 3
#: The convergence tolerance (chosen): the two finest levels' depths agree within 0.1 %, so the
#: quoted effects are good to about 0.1 percentage point, well below the gaps between steps.
RTOL = 1e-3
#: Segments before the junction in which the odd-even pattern is counted (issue 18's window).
SAWTOOTH_WINDOW = 20
#: Bisection of the printed scheme's breakdown velocity: upper end (the solver's largest
#: striking velocity) and the width at which it stops, m/s.
V_UPPER, V_TOL = 5000.0, 10.0
#: Parallel processes (the machine has two cores).
WORKERS = 2


def level_numerics(scheme: str, level: int):
    """``(Numerics, options)`` of numerics ``level``: cells doubled per level from 128
    (:func:`replicate.convergence.refined_numerics`) and the step halved with them. The paper
    scheme is explicit with a fixed dt, so its dt is halved too (measured at the case-3 shot: at
    the default dt, 2048 segments fold under the tip rules and the loaded junction);
    the admissible scheme's step is set by its CFL number at these shots, which halves it."""
    num, opts = refined_numerics("nodes", level, scheme=scheme)
    if scheme == "paper":
        num, opts = refined_numerics("dt", level, scheme=scheme, base=num, options=opts)
    return num, opts


def odd_even_load(nose: Nose) -> float:
    """What the odd-even pattern next to the junction does to the dynamic load on ``nose``.

    The static part of Eq. (17), A, gives the axial force A pi (r_J^2 - r_0^2) whatever the
    radii between (Eq. (19) telescopes), so a sawtooth cannot change it. The dynamic part,
    C Vz^2 sin^2(phi) at the scheme's node angles (Eqs. (11), (19)), depends on them: returned is
    its relative change, that force summed over the final nose as it is, over the same with the
    period-2 mode removed from the :data:`SAWTOOTH_WINDOW` nodes before the junction (radii replaced by
    (r_{j-1} + 2 r_j + r_{j+1}) / 4, which removes (-1)^j exactly and keeps a linear trend). The
    node next to the junction keeps its radius: averaging it with the junction's would also
    remove the step at the junction, which is not the odd-even pattern.
    """
    r, h = np.asarray(nose.r, float), np.asarray(nose.h, float)
    smooth = r.copy()
    j = np.arange(max(r.size - 1 - SAWTOOTH_WINDOW, 1), r.size - 2)
    smooth[j] = (r[j - 1] + 2.0 * r[j] + r[j + 1]) / 4.0
    dynamic = [volume_and_force(np.sin(node_angles(x, h)) ** 2, x, h, 0.0)[1] for x in (r, smooth)]
    return float(dynamic[0] / dynamic[1] - 1.0)


def run_step(task) -> dict:
    """One step at one level: the run with abrasion and its rigid twin (same scheme, options and
    numerics). ``task`` is ``(case_number, velocity_m_s, step_key, level)``; returns a row of
    :func:`compute`'s ``"runs"``."""
    n, v, key, level = task
    step, c = STEP[key], case(n)
    num, opts = level_numerics(step.scheme, level)
    kw = {"scheme": step.scheme, "numerics": num, **opts, **step.options}
    res, rigid = simulate(c, v, **kw), simulate(c, v, abrasion=False, **kw)
    r_j = float(res.nose.r[-1])
    row = {"case": n, "step": key, "level": level, "nodes": num.nodes}
    row |= {"dt_s": np.nan if num.dt is None else num.dt, "striking_velocity_m_s": v}
    row |= {"depth_m": res.depth, "tip_depth_m": res.tip_depth, "rigid_depth_m": rigid.depth}
    row |= {"rigid_tip_depth_m": rigid.tip_depth, "mass_loss": res.mass_loss}
    row |= {"valid": res.valid and rigid.valid, "reason": (rigid if res.valid else res).reason}
    row |= {"junction_radius_m": r_j, "static_load_fraction": (r_j / c.projectile.radius) ** 2}
    row |= {"sawtooth": res.nose.sawtooth(SAWTOOTH_WINDOW, 1)}
    row |= {"staircase": res.nose.sawtooth(SAWTOOTH_WINDOW, 2)}
    return row | {"odd_even_load": odd_even_load(res.nose) if step.scheme == "paper" else np.nan}


def breakdown_velocity(task) -> dict:
    """Bisect the striking velocity at which the printed scheme stops being valid.

    ``task`` is ``(case_number, level)``. Starts from the fastest test shot (which must be
    valid) and :data:`V_UPPER` (which must not be) and halves the bracket to :data:`V_TOL`; it
    finds one transition from valid to not valid, the first if validity changes only once. The
    reason is that of the run at ``invalid_from_m_s``.
    """
    n, level = task
    num, opts = level_numerics("paper", level)
    trial = partial(simulate, case(n), scheme="paper", numerics=num, **opts)
    lo, hi = fastest_shot(n), V_UPPER
    top = trial(hi)
    if not trial(lo).valid or top.valid:
        raise ValueError(f"case {n}: no change of validity between {lo} and {hi} m/s")
    reason = top.reason
    while hi - lo > V_TOL:
        mid = 0.5 * (lo + hi)
        res = trial(mid)
        if res.valid:
            lo = mid
        else:
            hi, reason = mid, res.reason
    out = {"case": n, "level": level, "nodes": num.nodes, "valid_to_m_s": lo}
    return out | {"invalid_from_m_s": hi, "reason": reason}


def compute() -> dict[str, pd.DataFrame]:
    """``"runs"`` (:func:`run_step` of every case, step and level) and ``"breakdown"``
    (:func:`breakdown_velocity` of each case at the finest level), over :data:`WORKERS` processes."""
    levels_down = reversed(range(LEVELS))
    tasks = [(n, fastest_shot(n), s.key, k) for k in levels_down for n in CASES for s in STEPS]
    with ProcessPoolExecutor(WORKERS, mp_context=multiprocessing.get_context("fork")) as pool:
        # the bisections, the longest jobs, first
        cut_jobs = [pool.submit(breakdown_velocity, (n, LEVELS - 1)) for n in CASES]
        rows = list(pool.map(run_step, tasks))
        cut_rows = [job.result() for job in cut_jobs]
    runs = pd.DataFrame(rows).sort_values(["case", "step", "level"], ignore_index=True)
    return {"runs": runs, "breakdown": pd.DataFrame(cut_rows)}


def status(depths, rigid, valid) -> str:
    """ "not valid" if a level is not valid, else "not converged" unless both the depths and the
    rigid depths (coarsest first) are :func:`replicate.convergence.converged`, else "converged"."""
    if not np.all(valid):
        return "not valid"
    ok = converged(depths, valid, RTOL) and converged(rigid, valid, RTOL)
    return "converged" if ok else "not converged"


def shares(table: pd.DataFrame) -> pd.DataFrame:
    """Add ``share``, ``increment`` and ``overshoot`` to a table of steps.

    ``table`` has one row per step of one case with ``step``, ``parent`` and ``effect`` (NaN
    where the step is not quoted). ``share`` = (effect - effect[printed]) / (effect[admissible] -
    effect[printed]); ``increment`` = share - share[parent] (NaN for the printed scheme or where
    either is NaN); ``overshoot`` is "beyond" for a share above 1, "backwards" below 0, else "".
    All NaN if either end is not quoted or they are equal.
    """
    out = table.copy()
    e = out.set_index("step")["effect"]
    start = e.get("printed", np.nan)
    span = e.get("admissible", np.nan) - start  # NaN if either end is not quoted
    span = np.nan if span == 0.0 else span
    share = out["share"] = (out["effect"] - start) / span + 0.0  # no -0.0 at the start
    out["increment"] = share - out["parent"].map(out.set_index("step")["share"]).astype(float)
    out["overshoot"] = np.select([share > 1.0, share < 0.0], ["beyond", "backwards"], "")
    return out


def steps_table(runs: pd.DataFrame) -> pd.DataFrame:
    """One row per case and step at the finest level: the numbers quoted, their :func:`status`,
    ``last_change`` (|depth finest / next coarser - 1|), :func:`effect` of the depths and of the tip
    depths (NaN unless converged), the junction radius (m) and (r_J / a)^2, :func:`shares` (per
    case) and ``survival`` (the false-nose bound's effect over the admissible one, its row only).
    """
    frames = []
    for n, g in runs.groupby("case", sort=True):
        rows = []
        for s in STEPS:
            lv = g[g["step"] == s.key].sort_values("level")
            fin = lv.iloc[-1]
            st = status(lv["depth_m"], lv["rigid_depth_m"], lv["valid"])
            row = {"case": n, "step": s.key, "label": s.label, "role": s.role, "parent": s.parent}
            row |= {"scheme": s.scheme} | fin[["striking_velocity_m_s", "nodes", "dt_s"]].to_dict()
            row |= {"status": st, "last_change": abs(fin["depth_m"] / lv["depth_m"].iloc[-2] - 1)}
            depths = fin[["depth_m", "tip_depth_m"]].to_numpy(float)
            eff = effect(depths, fin[["rigid_depth_m", "rigid_tip_depth_m"]].to_numpy(float))
            quoted = (*eff, fin["mass_loss"]) if st == "converged" else [np.nan] * 3
            row |= dict(zip(("effect", "tip_effect", "mass_loss"), quoted))
            rows.append(row | fin[["junction_radius_m", "static_load_fraction"]].to_dict())
        t = shares(pd.DataFrame(rows))
        admissible = t.set_index("step")["effect"]["admissible"]
        t["survival"] = np.where(t["role"] == "bound", t["effect"] / admissible, np.nan)
        frames.append(t)
    return pd.concat(frames, ignore_index=True)


def sawtooth_table(runs: pd.DataFrame) -> pd.DataFrame:
    """The odd-even pattern next to the junction per junction option (tip as printed), case and
    level: ``case``, ``junction``, ``nodes``, ``dt_s``, ``sawtooth`` (sign changes of the radius
    increments over the last :data:`SAWTOOTH_WINDOW` segments; a zigzag gives 19),
    ``staircase`` (of the second differences: alternately long and short steps give 18) and
    ``odd_even_load`` (:func:`odd_even_load`)."""
    junctions = ["printed", "pinned", "loaded"]  # the step keys of the junction options
    sel = runs[runs["step"].isin(junctions)].rename(columns={"step": "junction"})
    sel["junction"] = pd.Categorical(sel["junction"], junctions, ordered=True)
    cols = ["case", "junction", "nodes", "dt_s", "sawtooth", "staircase", "odd_even_load"]
    out = sel.sort_values(["case", "junction", "nodes"])[cols].reset_index(drop=True)
    return out.astype({"junction": str})


def numbers(table: pd.DataFrame, breakdown: pd.DataFrame, saw: pd.DataFrame) -> dict:
    """The numbers the chapter quotes, keyed ``decomp_*``, at 3 significant digits
    (:func:`analysis.headline.stable`; velocities and the shank radius 4): effects, shares,
    increments and survivals in percent; ``_factor``: a step's effect over the printed scheme's;
    radii in mm; velocities in m/s. A step that is not quoted has no key (so prose that quotes it
    fails to build), only its ``_status`` and ``_change_pct`` (the last change).
    """
    out = {"decomp_rtol_pct": 100 * RTOL, "decomp_window": SAWTOOTH_WINDOW}
    for n, g in table.groupby("case", sort=True):
        c, t = f"decomp_c{n}", g.set_index("step")
        out[f"{c}_v"] = t["striking_velocity_m_s"].iloc[0]
        out[f"{c}_nodes"] = int(t["nodes"].max())
        out[f"{c}_dt_ns"] = 1e9 * t.loc["printed", "dt_s"]
        out[f"{c}_a_mm"] = 1e3 * case(n).projectile.radius
        for key, row in t.iterrows():
            out[f"{c}_{key}_status"] = row["status"]
            out[f"{c}_{key}_change_pct"] = 100 * row["last_change"]
            if row["status"] != "converged":
                continue
            out[f"{c}_{key}_pct"] = 100 * row["effect"]
            out[f"{c}_{key}_tip_pct"] = 100 * row["tip_effect"]
            if row["role"] == "bound":
                out[f"{c}_{key}_survival_pct"] = 100 * row["survival"]
            elif np.isfinite(row["share"]):
                if key != "printed" and np.isfinite(t.loc["printed", "effect"]):
                    out[f"{c}_{key}_factor"] = row["effect"] / t.loc["printed", "effect"]
                out[f"{c}_{key}_share_pct"] = 100 * row["share"]
                if np.isfinite(row["increment"]):
                    out[f"{c}_{key}_increment_pct"] = 100 * row["increment"]
        for key in ("printed", "loaded"):
            out[f"{c}_{key}_rj_mm"] = 1e3 * t.loc[key, "junction_radius_m"]
            out[f"{c}_{key}_load_drop_pct"] = 100 * (1 - t.loc[key, "static_load_fraction"])
        for row in breakdown[breakdown["case"] == n].sort_values("level").itertuples():
            out[f"{c}_breakdown_{row.nodes}_valid_to"] = row.valid_to_m_s
            out[f"{c}_breakdown_{row.nodes}_invalid_from"] = row.invalid_from_m_s
            out[f"{c}_breakdown_{row.nodes}_reason"] = row.reason
        for j, gj in saw[saw["case"] == n].groupby("junction"):
            for col in ("sawtooth", "staircase"):
                out[f"{c}_{j}_{col}_min"] = int(gj[col].min())
                out[f"{c}_{j}_{col}_max"] = int(gj[col].max())
            fine = gj.sort_values("nodes").iloc[-1]
            out[f"{c}_{j}_odd_even_load_pct"] = -100 * fine["odd_even_load"]
    # velocities and the shank radius (inputs and bisection ends) keep 4 digits, the rest 3
    exact = ("_v", "_valid_to", "_invalid_from", "_a_mm")
    return {k: stable(v, 4 if k.endswith(exact) else 3) for k, v in out.items()}
