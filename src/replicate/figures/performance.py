"""Figures of the performance appendix, drawn from ``benchmarks/results.json`` (``make bench``).

Every function takes the parsed results (a dict, see :func:`load_results`) or a path to the JSON
file and returns ``(fig, data)``: the Matplotlib figure and a :class:`pandas.DataFrame` (or a dict
of them) of exactly what was plotted, with unit-suffixed column names. Times are CPU seconds of
one single-threaded run (``cpu_s``); errors are relative (dimensionless). A point whose error is
exactly zero (a reference level) cannot be drawn on a log axis: its plotted error is NaN.

The benchmarks time the numerical procedure of Eqs. (8)-(22): the paper's node scheme
(``scheme="paper"``), the default Hamilton-Jacobi scheme (``scheme="godunov"``) and a plain-Python
transcription of Eqs. (8)-(22) (``benchmarks/baseline.py``).
"""

from __future__ import annotations

import json
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

__all__ = [
    "RESULTS",
    "fig_scaling",
    "fig_spatial_convergence",
    "fig_speed",
    "fig_work_precision",
    "load_results",
    "machine_summary",
    "target_verdicts",
]

#: Default location of the benchmark results: ``benchmarks/results.json`` in the repository.
RESULTS = Path(__file__).resolve().parents[3] / "benchmarks" / "results.json"

_METHOD_STYLE = {
    "paper": ("tab:red", "s"),
    "godunov_euler": ("tab:orange", "^"),
    "godunov_midpoint": ("tab:blue", "o"),
    "baseline": ("tab:gray", "D"),
    "godunov": ("tab:blue", "o"),
}


def load_results(results=None) -> dict:
    """The benchmark results: ``results`` itself if a dict, else the JSON file at ``results``
    (default :data:`RESULTS`)."""
    if isinstance(results, dict):
        return results
    path = Path(RESULTS if results is None else results)
    if not path.exists():
        raise ValueError(f"no benchmark results at {path}: run `make bench` first")
    return json.loads(path.read_text())


def machine_summary(results=None) -> str:
    """One line naming the machine and the versions the benchmarks ran with."""
    m = load_results(results)["machine"]
    v = m["versions"]
    return (f"{m['cpu_model']}, {m['cores']} cores; Python {m['python']}, numpy {v['numpy']}, "
            f"numba {v['numba']}, pandas {v['pandas']}")


def target_verdicts(results=None) -> pd.DataFrame:
    """The performance targets and whether they were met: columns ``target``, ``limit``, ``verdict``
    (no measured values, which change from run to run)."""
    labels = {"converged_run": "one converged run (0.1 % in depth and mass loss)",
              "sweep": "Figs. 4-5 sweep (100 runs, default scheme)",
              "speedup": "speed-up over the plain-Python baseline, identical numerics"}
    rows = []
    for t in load_results(results)["targets"]:
        if t["unit"] == "x":
            limit = f">= {t['limit']:g}x"
        elif t["limit"] < 1:
            limit = f"<= {1e3 * t['limit']:g} ms"
        else:
            limit = f"<= {t['limit']:g} s"
        rows.append({"target": labels.get(t["name"], t["name"]), "limit": limit,
                     "verdict": "met" if t["met"] else "missed"})
    return pd.DataFrame(rows)


def _positive(x):
    x = np.asarray(x, dtype=float)
    return np.where(x > 0, x, np.nan)


def fig_speed(results=None):
    """Seconds per run and per sweep: baseline against the package (bars, log scale).

    Left: one run of case 3 at 1000 m/s, the baseline and ``scheme="paper"`` at identical numerics
    and the default scheme at its defaults. Right: the 100 runs behind Figs. 4 and 5 with
    ``rp.sweep``, both schemes at their defaults, with the 3 s target.

    Returns
    -------
    fig, data : Figure, DataFrame
        Columns ``panel``, ``what``, ``numerics``, ``cpu_s``, ``wall_s``.
    """
    res = load_results(results)
    s, sw = res["single_run"], res["sweep"]
    pn, gn = s["paper_numerics"], s["godunov_numerics"]
    paper_num = f"dt {pn['dt_s']:.3g} s, {pn['nodes']} nodes"
    god_num = f"dt <= {gn['dt_s']:.3g} s, {gn['nodes']} nodes, {gn['integrator']}"
    data = pd.DataFrame([
        ("single run", "baseline (plain Python)", paper_num, s["baseline_s"], s["wall_s"]["baseline"]),
        ("single run", "package, scheme='paper'", paper_num, s["package_paper_s"], s["wall_s"]["paper"]),
        ("single run", "package, scheme='godunov'", god_num, s["godunov_s"], s["wall_s"]["godunov"]),
        ("sweep", "rp.sweep, scheme='paper'", "defaults", sw["paper_s"], sw["paper_wall_s"]),
        ("sweep", "rp.sweep, scheme='godunov'", "defaults", sw["godunov_s"], sw["godunov_wall_s"]),
    ], columns=["panel", "what", "numerics", "cpu_s", "wall_s"])
    fig, axes = plt.subplots(2, 1, figsize=(7.0, 4.3), height_ratios=(3, 2), sharex=True)
    colours = {"single run": ["tab:gray", "tab:red", "tab:blue"], "sweep": ["tab:red", "tab:blue"]}
    titles = {"single run": f"one run, case 3 at 1000 m/s (baseline / paper at identical numerics: "
                            f"{s['ratio_baseline_to_paper']:.0f}x)",
              "sweep": f"the Figs. 4-5 sweep, {sw['runs']} runs"}
    targets = {"single run": (0.05, "target 50 ms"), "sweep": (3.0, "target 3 s")}
    for ax, panel in zip(axes, ("single run", "sweep")):
        d = data[data["panel"] == panel].reset_index(drop=True)
        y = np.arange(len(d))
        ax.barh(y, d["cpu_s"], color=colours[panel], height=0.6)
        for yi, (t, what) in enumerate(zip(d["cpu_s"], d["what"])):
            value = f"{1e3 * t:.3g} ms" if t < 1 else f"{t:.3g} s"
            ax.text(t * 1.15, yi, f"{what}: {value}", va="center", fontsize=8.5)
        ax.set_yticks([])
        ax.set_ylim(len(d) - 0.5, -0.5)
        ax.set_xscale("log")
        ax.axvline(targets[panel][0], color="k", ls="--", lw=1, label=targets[panel][1])
        ax.set_title(titles[panel])
        ax.legend(loc="lower right")
    axes[1].set_xlim(data["cpu_s"].min() / 3, data["cpu_s"].max() * 300)
    axes[1].set_xlabel("CPU time (s)")
    return fig, data


def fig_work_precision(results=None):
    """Work-precision diagram: relative error in depth and in mass loss against CPU time per run.

    Case 3 at 1000 m/s, 128 nodes, over a range of dt; each method's error is measured against a
    Richardson-extrapolated reference (in dt) of the same spatial discretisation. Open symbols
    mark each method's default dt; the dashed line is 0.1 %.

    Returns
    -------
    fig, data : Figure, DataFrame
        Columns ``method``, ``dt_s``, ``steps``, ``cpu_s``, ``depth_m``, ``mass_loss``,
        ``depth_error``, ``mass_loss_error`` (NaN where exactly 0), ``default_numerics``.
    """
    res = load_results(results)
    wp = res["work_precision"]
    frames = []
    for key, meth in wp["methods"].items():
        rows = pd.DataFrame(meth["rows"])
        frames.append(pd.DataFrame({
            "method": meth["label"], "dt_s": rows["dt_s"], "steps": rows["steps"],
            "cpu_s": rows["seconds"], "depth_m": rows["depth_m"], "mass_loss": rows["mass_loss"],
            "depth_error": _positive(rows["depth_error"]),
            "mass_loss_error": _positive(rows["mass_loss_error"]),
            "default_numerics": np.isclose(rows["dt_s"], meth["default_dt_s"], rtol=1e-9, atol=0),
            "_key": key}))
    data = pd.concat(frames, ignore_index=True)
    fig, axes = plt.subplots(1, 2, figsize=(8.0, 4.2), sharex=True)
    for ax, col, name in zip(axes, ("depth_error", "mass_loss_error"), ("depth", "mass loss")):
        for key, d in data.groupby("_key", sort=False):
            colour, marker = _METHOD_STYLE[key]
            ref = wp["methods"][key]["reference"]
            orders = [ref[q]["observed_order"] for q in ("depth_m", "mass_loss")]
            label = d["method"].iloc[0] + ": observed order in dt " + ", ".join(
                "n/a" if o is None else f"{o:.2f}" for o in orders) + " (depth, mass loss)"
            ax.loglog(d["cpu_s"], d[col], marker=marker, color=colour, ms=4, lw=1, label=label)
            dd = d[d["default_numerics"]]
            ax.loglog(dd["cpu_s"], dd[col], marker=marker, ls="none", ms=10, mfc="none", mec=colour)
        ax.axhline(1e-3, color="k", ls="--", lw=1)
        ax.set_xlabel("CPU time per run (s)")
        ax.set_ylabel(f"relative error in {name}")
        ax.set_title(f"{name}, case {wp['case']}, {wp['velocity_m_s']:.0f} m/s, {wp['nodes']} nodes")
    handles, labels = axes[0].get_legend_handles_labels()
    handles.append(plt.Line2D([], [], marker="o", ls="none", ms=10, mfc="none", mec="k"))
    labels.append("each method's default dt")
    handles.append(plt.Line2D([], [], color="k", ls="--", lw=1))
    labels.append("0.1 %")
    fig.legend(handles, labels, loc="outside lower center", ncols=2)
    return fig, data.drop(columns="_key")


def fig_spatial_convergence(results=None):
    """Spatial convergence of the default scheme: relative error against the node count.

    Case 3 at 1000 m/s, midpoint integration at a small dt; the reference is extrapolated in the
    node count (Richardson, observed order). The mass loss of the default scheme obeys the exact
    law of Eq. (4) at every node count; its error against the exact law is drawn too.

    Returns
    -------
    fig, data : Figure, DataFrame
        Columns ``nodes``, ``steps``, ``cpu_s``, ``depth_m``, ``mass_loss``, ``depth_error``,
        ``mass_loss_error``, ``mass_loss_error_vs_exact`` (NaN where exactly 0).
    """
    res = load_results(results)
    sp = res["spatial"]
    rows = pd.DataFrame(sp["rows"])
    data = pd.DataFrame({"nodes": rows["nodes"], "steps": rows["steps"], "cpu_s": rows["seconds"],
                         "depth_m": rows["depth_m"], "mass_loss": rows["mass_loss"],
                         "depth_error": _positive(rows["depth_error"]),
                         "mass_loss_error": _positive(rows["mass_loss_error"]),
                         "mass_loss_error_vs_exact": _positive(rows["mass_loss_error_vs_exact"])})
    order = sp["reference"]["depth_m"]["observed_order"]
    fig, ax = plt.subplots()
    ax.loglog(data["nodes"], data["depth_error"], "o-", color="tab:blue",
              label="depth" + ("" if order is None else f" (observed order {order:.2f})"))
    ax.loglog(data["nodes"], data["mass_loss_error"], "s-", color="tab:green",
              label="mass loss, against the extrapolated reference")
    ax.loglog(data["nodes"], data["mass_loss_error_vs_exact"], "v:", color="tab:green",
              label="mass loss, against the exact law of Eq. (4)")
    ax.axhline(1e-3, color="k", ls="--", lw=1, label="0.1 %")
    ax.set_xscale("log", base=2)
    ax.set_xlabel("radial cells (nodes)")
    ax.set_ylabel("relative error")
    ax.set_title(f"default scheme, case {sp['case']}, {sp['velocity_m_s']:.0f} m/s, dt {sp['dt_s']:.3g} s")
    ax.legend(loc="center right")
    return fig, data


def _power_law_panel(ax, table, x, y, fit_from, series, symbol, exponent):
    """Draw each method's cost ``y`` against ``x`` on log axes with its power law fitted from
    ``x >= fit_from``; the legend gives the exponent stored in results.json. Returns the fits."""
    fits = []
    for key, d in table.groupby("_key", sort=False):
        colour, marker = _METHOD_STYLE[key]
        e, name = exponent(key), d[series].iloc[0]
        ax.loglog(d[x], d[y], marker=marker, color=colour, ls="none", ms=5, label=f"{name}: {symbol}^{e:.2f}")
        big = d[d[x] >= fit_from]
        coef = np.polyfit(np.log(big[x]), np.log(big[y]), 1)
        ends = np.array([big[x].min(), big[x].max()], dtype=float)
        ax.loglog(ends, np.exp(np.polyval(coef, np.log(ends))), color=colour, lw=1)
        fits.append({"panel": x, "series": name, "exponent": e})
    return fits


def fig_scaling(results=None):
    """Cost against the node count (per step) and against the number of steps (per run).

    Left: CPU seconds per time step against nodes at a fixed dt, for both schemes and the
    baseline, with least-squares power-law fits over >= 64 nodes. Right: CPU seconds per run against
    the number of steps at 128 nodes (the work-precision runs), with fits over >= 500 steps.

    Returns
    -------
    fig, data : Figure, dict of DataFrame
        ``"nodes"``: ``implementation``, ``nodes``, ``steps``, ``cpu_s``, ``cpu_s_per_step``;
        ``"steps"``: ``method``, ``steps``, ``dt_s``, ``cpu_s``; ``"fits"``: ``panel``,
        ``series``, ``exponent``.
    """
    res = load_results(results)
    sc, wp = res["scaling"], res["work_precision"]
    names = {"godunov": "package, scheme='godunov'", "paper": "package, scheme='paper'",
             "baseline": "baseline (plain Python)"}
    nodes = pd.concat([pd.DataFrame({"implementation": names.get(k, k), "nodes": [r["nodes"] for r in rs],
                                     "steps": [r["steps"] for r in rs], "cpu_s": [r["seconds"] for r in rs],
                                     "cpu_s_per_step": [r["seconds_per_step"] for r in rs], "_key": k})
                       for k, rs in sc["nodes"]["rows"].items()], ignore_index=True)
    steps = pd.concat([pd.DataFrame({"method": m["label"], "steps": [r["steps"] for r in m["rows"]],
                                     "dt_s": [r["dt_s"] for r in m["rows"]],
                                     "cpu_s": [r["seconds"] for r in m["rows"]], "_key": k})
                       for k, m in wp["methods"].items()], ignore_index=True)
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(8.0, 4.6))
    fits = _power_law_panel(ax1, nodes, "nodes", "cpu_s_per_step", 64, "implementation", "N",
                            lambda key: sc["nodes"]["exponent_seconds_per_step"][key]["nodes_ge_64"])
    ax1.set_xscale("log", base=2)
    ax1.set_xlabel("nodes")
    ax1.set_ylabel("CPU time per step (s)")
    ax1.set_title(f"cost per step, dt {sc['nodes']['dt_s']:.3g} s")
    ax1.legend(loc="upper center", bbox_to_anchor=(0.5, -0.18))
    fits += _power_law_panel(ax2, steps, "steps", "cpu_s", 500, "method", "steps",
                             lambda key: sc["steps"]["exponent_seconds_per_run"][key])
    ax2.set_xlabel("time steps per run")
    ax2.set_ylabel("CPU time per run (s)")
    ax2.set_title(f"cost per run, {sc['steps']['nodes']} nodes")
    ax2.legend(loc="upper center", bbox_to_anchor=(0.5, -0.18))
    return fig, {"nodes": nodes.drop(columns="_key"), "steps": steps.drop(columns="_key"),
                 "fits": pd.DataFrame(fits)}
