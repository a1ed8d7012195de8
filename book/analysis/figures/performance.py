"""Figures and tables of the performance appendix, drawn from the benchmark results.

The results are the parsed ``benchmarks/results.json`` that ``make bench`` writes (a dict); the
caller reads the file and passes the dict in, so nothing here depends on where the repository is.
Every figure function returns ``(fig, data)``: the Matplotlib figure and a
:class:`pandas.DataFrame` (or a dict of them) of exactly what was plotted, with unit-suffixed
column names. Times are CPU seconds of one single-threaded run (``cpu_s``); errors are relative
(dimensionless). A point whose error is exactly zero (a reference level) cannot be drawn on a log
axis, and a run that is not valid (:attr:`replicate.Result.valid`) is not drawn: their plotted
error is NaN. Table functions return DataFrames of display strings with short columns.

The benchmarks time the numerical procedure of Eqs. (8)-(22): the paper's node scheme
(``scheme="paper"``), the default Hamilton-Jacobi scheme (``scheme="godunov"``) and a plain-Python
transcription of Eqs. (8)-(22) (``benchmarks/baseline.py``).
"""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

__all__ = [
    "compile_table",
    "fig_scaling",
    "fig_spatial_convergence",
    "fig_speed",
    "fig_work_precision",
    "grid_summary",
    "machine_summary",
    "order_table",
    "provenance_summary",
    "speed_table",
    "target_verdicts",
]

_METHOD_STYLE = {
    "paper": ("tab:red", "s"),
    "godunov_euler": ("tab:orange", "^"),
    "godunov_midpoint": ("tab:blue", "o"),
    "baseline": ("tab:gray", "D"),
    "godunov": ("tab:blue", "o"),
}
_TARGET_LABELS = {
    "converged_run": "one converged run (0.1 % in depth and mass loss)",
    "sweep": "the default scheme's runs behind Figs. 4 and 5",
    "speedup": "speed-up over the plain-Python baseline, identical numerics",
}


def _check(results) -> dict:
    if not isinstance(results, dict) or "machine" not in results:
        raise TypeError(
            "results must be the dict parsed from benchmarks/results.json (make bench), "
            f"got {type(results).__name__}"
        )
    return results


def _ms(seconds: float) -> str:
    return f"{1e3 * seconds:.3g} ms" if seconds < 1 else f"{seconds:.3g} s"


def _order(x: float | None) -> str:
    return "n/a" if x is None else f"{x:.2f}"


def machine_summary(results: dict) -> str:
    """One line naming the machine and the versions the benchmarks ran with."""
    m = _check(results)["machine"]
    v = m["versions"]
    return (
        f"{m['cpu_model']}, {m['cores']} cores; Python {m['python']}, numpy {v['numpy']}, "
        f"numba {v['numba']}, pandas {v['pandas']}"
    )


def provenance_summary(results: dict) -> str:
    """One line naming the commit whose kernels were measured and whether the tree was clean."""
    prov = _check(results)["provenance"]
    state = "with uncommitted changes" if prov["dirty"] else "clean tree"
    kernels = prov["dirty_kernel_sources"]
    changed = f", {len(kernels)} kernel source files among them" if kernels else ""
    return (
        f"commit {prov['commit'][:12]} ({state}{changed}); kernel sources sha256 "
        f"{prov['kernel_sha256'][:12]}"
    )


def target_verdicts(results: dict) -> pd.DataFrame:
    """The performance targets: columns ``target``, ``limit``, ``measured``, ``verdict``."""
    rows = []
    for t in _check(results)["targets"]:
        if t["unit"] == "x":
            limit, measured = f">= {t['limit']:g}x", f"{t['value']:.0f}x"
        else:
            limit, measured = f"<= {_ms(t['limit'])}", _ms(t["value"])
        rows.append(
            {
                "target": _TARGET_LABELS.get(t["name"], t["name"]),
                "limit": limit,
                "measured": measured,
                "verdict": "met" if t["met"] else "missed",
            }
        )
    return pd.DataFrame(rows)


def speed_table(results: dict) -> pd.DataFrame:
    """CPU time of one run of each implementation and the ratios: columns ``what``,
    ``numerics``, ``CPU time per run``."""
    s = _check(results)["single_run"]
    pn, gn = s["paper_numerics"], s["godunov_numerics"]
    paper_num = f"dt {pn['dt_s']:.3g} s, {pn['nodes']} nodes"
    rows = [
        ("baseline (plain Python)", paper_num, _ms(s["baseline_s"])),
        ("package, scheme='paper'", paper_num, _ms(s["package_paper_s"])),
        (
            "package, scheme='godunov'",
            f"dt <= {gn['dt_s']:.3g} s, {gn['nodes']} nodes, {gn['integrator']}",
            _ms(s["godunov_s"]),
        ),
        ("baseline / paper", "identical", f"{s['ratio_baseline_to_paper']:.0f}x"),
        ("baseline / godunov", "each its defaults", f"{s['ratio_baseline_to_godunov']:.0f}x"),
    ]
    return pd.DataFrame(rows, columns=["what", "numerics", "CPU time per run"])


def compile_table(results: dict) -> pd.DataFrame:
    """Wall time of the first calls (compile or cache load): columns ``what``, ``paper``,
    ``godunov``."""
    comp = _check(results)["compile"]
    cold, first = comp["cold"], comp["first_call_s"]
    rows = [
        ("first call, numba cache on disk", _ms(first["paper"]), _ms(first["godunov"])),
        (
            "first call, fresh interpreter, empty cache",
            _ms(cold["paper_first_call_s"]),
            _ms(cold["godunov_first_call_s"]),
        ),
        (
            "second call in that interpreter",
            _ms(cold["paper_second_call_s"]),
            _ms(cold["godunov_second_call_s"]),
        ),
    ]
    return pd.DataFrame(rows, columns=["what", "paper", "godunov"])


def order_table(results: dict) -> pd.DataFrame:
    """Observed orders of convergence in dt (work-precision) and in nodes (spatial): columns
    ``method``, ``refined``, ``depth``, ``mass loss`` (observed order, or "n/a" with the
    reference's status)."""
    res = _check(results)

    def cell(ref):
        order = ref["observed_order"]
        return (
            _order(order) if ref["status"] == "asymptotic" else f"{_order(order)} ({ref['status']})"
        )

    rows = [
        (m["label"], "dt", cell(m["reference"]["depth_m"]), cell(m["reference"]["mass_loss"]))
        for m in res["work_precision"]["methods"].values()
    ]
    ref = res["spatial"]["reference"]
    rows.append(
        ("godunov, midpoint (default)", "nodes", cell(ref["depth_m"]), cell(ref["mass_loss"]))
    )
    return pd.DataFrame(rows, columns=["method", "refined", "depth", "mass loss"])


def grid_summary(results: dict) -> str:
    """One sentence on the calibration grid's wall time with one worker and with a pool."""
    grid = _check(results)["calibration_grid"]
    same = "the same" if grid["same_loglik"] else "different"
    return (
        f"The calibration grid of the series {grid['series']!r} ({grid['grid'][0]} values of A x "
        f"{grid['grid'][1]} of kappa, {grid['runs']} runs) took {grid['serial_s']:.2g} s with one "
        f"worker, {grid['new_pool_s']:.2g} s on a new pool of {grid['workers']} processes and "
        f"{grid['warm_pool_s']:.2g} s on a pool that had run it once (wall time, median of "
        f"{grid['repeats']}: speed-ups {grid['ratio_serial_to_new_pool']:.2f} and "
        f"{grid['ratio_serial_to_warm_pool']:.2f}), with {same} log-likelihoods; the load average "
        f"of the machine was {grid['load_average'][0]:.1f} at the time."
    )


def _positive(x, valid=None):
    """Errors to draw on a log axis: NaN where zero (a reference level) or the run is invalid."""
    x = np.asarray(x, dtype=float)
    keep = x > 0 if valid is None else (x > 0) & np.asarray(valid, dtype=bool)
    return np.where(keep, x, np.nan)


def fig_speed(results: dict):
    """CPU time per run and of the sweeps behind Figs. 4 and 5 (bars, log scale).

    Top: one run of case 3 at 1000 m/s, the baseline and ``scheme="paper"`` at identical numerics
    and the default scheme at its defaults, with the 50 ms target. Bottom: the ``rp.sweep`` calls
    behind Figs. 4 and 5, per scheme at its defaults, with the 3 s target (for the default
    scheme's share). The labels count the runs that are not valid (:attr:`replicate.Result.valid`):
    they are timed as the figures make them.

    Returns
    -------
    fig, data : Figure, DataFrame
        Columns ``panel``, ``what``, ``runs``, ``invalid_runs``, ``cpu_s``.
    """
    res = _check(results)
    s, sw = res["single_run"], res["sweep"]

    def swept(scheme):
        runs, invalid = sw["runs"][scheme], sw["invalid_runs"][scheme]
        what = f"{scheme}, {runs} runs" + (f" ({invalid} invalid)" if invalid else "")
        return ("sweep", what, runs, invalid, sw[f"{scheme}_s"])

    single_runs = [
        ("baseline (plain Python)", "baseline", s["baseline_s"]),
        ("package, scheme='paper'", "paper", s["package_paper_s"]),
        ("package, scheme='godunov'", "godunov", s["godunov_s"]),
    ]
    data = pd.DataFrame(
        [
            ("single run", what, 1, int(not s["valid"].get(key, True)), cpu)
            for what, key, cpu in single_runs
        ]
        + [swept("paper"), swept("godunov")],
        columns=["panel", "what", "runs", "invalid_runs", "cpu_s"],
    )
    fig, axes = plt.subplots(2, 1, figsize=(7.0, 4.6), height_ratios=(3, 2), sharex=True)
    colours = {"single run": ["tab:gray", "tab:red", "tab:blue"], "sweep": ["tab:red", "tab:blue"]}
    targets = {"single run": (0.05, "50 ms"), "sweep": (3.0, "3 s")}
    titles = {
        "single run": f"one run, case {s['case']} at {s['velocity_m_s']:.0f} m/s",
        "sweep": "the sweeps behind Figs. 4 and 5",
    }
    for ax, panel in zip(axes, ("single run", "sweep")):
        d = data[data["panel"] == panel].reset_index(drop=True)
        y = np.arange(len(d))
        ax.barh(y, d["cpu_s"], color=colours[panel], height=0.6)
        for yi, (t, what) in enumerate(zip(d["cpu_s"], d["what"])):
            ax.text(t * 1.15, yi, f"{what}: {_ms(t)}", va="center")
        ax.set_yticks([])
        ax.set_ylim(len(d) - 0.5, -0.5)
        ax.set_xscale("log")
        ax.axvline(targets[panel][0], color="k", ls="--", lw=1)
        ax.set_title(f"{titles[panel]} (dashed: target {targets[panel][1]})")
    axes[1].set_xlim(data["cpu_s"].min() / 3, data["cpu_s"].max() * 1e4)  # room for the labels
    axes[1].set_xlabel("CPU time (s)")
    return fig, data


def fig_work_precision(results: dict):
    """Work-precision diagram: relative error in depth and in mass loss against CPU time per run.

    Case 3 at 1000 m/s, 128 nodes, over a range of dt; each method's error is measured against its
    own reference extrapolated in dt (:func:`replicate.convergence.extrapolate`), at the same
    spatial discretisation. Open symbols mark each method's default dt; the dashed line is 0.1 %.

    Returns
    -------
    fig, data : Figure, DataFrame
        Columns ``method``, ``dt_s``, ``steps``, ``cpu_s``, ``depth_m``, ``mass_loss``, ``valid``,
        ``depth_error``, ``mass_loss_error`` (NaN where exactly 0 or not valid),
        ``default_numerics``.
    """
    wp = _check(results)["work_precision"]
    frames = []
    for key, meth in wp["methods"].items():
        rows = pd.DataFrame(meth["rows"])
        frames.append(
            pd.DataFrame(
                {
                    "method": meth["label"],
                    "dt_s": rows["dt_s"],
                    "steps": rows["steps"],
                    "cpu_s": rows["seconds"],
                    "depth_m": rows["depth_m"],
                    "mass_loss": rows["mass_loss"],
                    "valid": rows["valid"].astype(bool),
                    "depth_error": _positive(rows["depth_error"], rows["valid"]),
                    "mass_loss_error": _positive(rows["mass_loss_error"], rows["valid"]),
                    "default_numerics": np.isclose(
                        rows["dt_s"], meth["default_dt_s"], rtol=1e-9, atol=0
                    ),
                    "_key": key,
                }
            )
        )
    data = pd.concat(frames, ignore_index=True)
    fig, axes = plt.subplots(1, 2, figsize=(7.0, 4.8), sharex=True, sharey=True)
    for ax, col, name in zip(axes, ("depth_error", "mass_loss_error"), ("depth", "mass loss")):
        for key, d in data.groupby("_key", sort=False):
            colour, marker = _METHOD_STYLE[key]
            ax.loglog(
                d["cpu_s"],
                d[col],
                marker=marker,
                color=colour,
                ms=4,
                lw=1,
                label=d["method"].iloc[0],
            )
            dd = d[d["default_numerics"]]
            ax.loglog(dd["cpu_s"], dd[col], marker=marker, ls="none", ms=10, mfc="none", mec=colour)
        ax.axhline(1e-3, color="k", ls="--", lw=1)
        ax.set_xlabel("CPU time per run (s)")
        ax.set_title(f"error in {name}")
    axes[0].set_ylabel("relative error")
    handles, labels = axes[0].get_legend_handles_labels()
    handles.append(plt.Line2D([], [], marker="o", ls="none", ms=10, mfc="none", mec="k"))
    labels.append("each method's default dt")
    handles.append(plt.Line2D([], [], color="k", ls="--", lw=1))
    labels.append("0.1 %")
    fig.legend(handles, labels, loc="outside lower center", ncols=2)
    return fig, data.drop(columns="_key")


def fig_spatial_convergence(results: dict):
    """Spatial convergence of the default scheme: relative error against the node count.

    Case 3 at 1000 m/s, midpoint integration at a small dt; the reference is extrapolated in the
    node count (:func:`replicate.convergence.extrapolate`). The mass loss of the default scheme
    obeys the exact law of Eq. (4) at every node count; its error against the exact law is drawn
    too.

    Returns
    -------
    fig, data : Figure, DataFrame
        Columns ``nodes``, ``steps``, ``cpu_s``, ``depth_m``, ``mass_loss``, ``valid``,
        ``depth_error``, ``mass_loss_error``, ``mass_loss_error_vs_exact`` (NaN where exactly 0
        or not valid).
    """
    sp = _check(results)["spatial"]
    rows = pd.DataFrame(sp["rows"])
    valid = rows["valid"].astype(bool)
    data = pd.DataFrame(
        {
            "nodes": rows["nodes"],
            "steps": rows["steps"],
            "cpu_s": rows["seconds"],
            "depth_m": rows["depth_m"],
            "mass_loss": rows["mass_loss"],
            "valid": valid,
            "depth_error": _positive(rows["depth_error"], valid),
            "mass_loss_error": _positive(rows["mass_loss_error"], valid),
            "mass_loss_error_vs_exact": _positive(rows["mass_loss_error_vs_exact"], valid),
        }
    )
    fig, ax = plt.subplots()
    ax.loglog(data["nodes"], data["depth_error"], "o-", color="tab:blue", label="depth")
    ax.loglog(
        data["nodes"],
        data["mass_loss_error"],
        "s-",
        color="tab:green",
        label="mass loss, against the extrapolation",
    )
    ax.loglog(
        data["nodes"],
        data["mass_loss_error_vs_exact"],
        "v:",
        color="tab:green",
        label="mass loss, against Eq. (4) exactly",
    )
    ax.axhline(1e-3, color="k", ls="--", lw=1, label="0.1 %")
    ax.set_xscale("log", base=2)
    ax.set_xlabel("radial cells (nodes)")
    ax.set_ylabel("relative error")
    ax.set_title(f"default scheme, case {sp['case']}, {sp['velocity_m_s']:.0f} m/s")
    ax.legend(loc="center right")
    return fig, data


def _power_law_panel(ax, table, x, y, fit_from, series, symbol, exponent):
    """Draw each method's cost ``y`` against ``x`` on log axes with its power law fitted from
    ``x >= fit_from``; the legend gives the exponent stored in results.json. Returns the fits."""
    fits = []
    for key, d in table.groupby("_key", sort=False):
        colour, marker = _METHOD_STYLE[key]
        e, name = exponent(key), d[series].iloc[0]
        ax.loglog(
            d[x],
            d[y],
            marker=marker,
            color=colour,
            ls="none",
            ms=5,
            label=f"{name}: {symbol}^{e:.2f}",
        )
        big = d[d[x] >= fit_from]
        coef = np.polyfit(np.log(big[x]), np.log(big[y]), 1)
        ends = np.array([big[x].min(), big[x].max()], dtype=float)
        ax.loglog(ends, np.exp(np.polyval(coef, np.log(ends))), color=colour, lw=1)
        fits.append({"panel": x, "series": name, "exponent": e})
    return fits


def fig_scaling(results: dict):
    """Cost against the node count (per step) and against the number of steps (per run).

    Top: CPU seconds per time step against nodes at a fixed dt, for both schemes and the
    baseline, with least-squares power-law fits over >= 64 nodes. Bottom: CPU seconds per run
    against the number of steps at 128 nodes (the work-precision runs), with fits over >= 500
    steps.

    Returns
    -------
    fig, data : Figure, dict of DataFrame
        ``"nodes"``: ``implementation``, ``nodes``, ``steps``, ``cpu_s``, ``cpu_s_per_step``;
        ``"steps"``: ``method``, ``steps``, ``dt_s``, ``cpu_s``; ``"fits"``: ``panel``,
        ``series``, ``exponent``.
    """
    res = _check(results)
    sc, wp = res["scaling"], res["work_precision"]
    names = {"godunov": "scheme='godunov'", "paper": "scheme='paper'", "baseline": "baseline"}
    nodes = pd.concat(
        [
            pd.DataFrame(
                {
                    "implementation": names.get(k, k),
                    "nodes": [r["nodes"] for r in rs],
                    "steps": [r["steps"] for r in rs],
                    "cpu_s": [r["seconds"] for r in rs],
                    "cpu_s_per_step": [r["seconds_per_step"] for r in rs],
                    "_key": k,
                }
            )
            for k, rs in sc["nodes"]["rows"].items()
        ],
        ignore_index=True,
    )
    steps = pd.concat(
        [
            pd.DataFrame(
                {
                    "method": m["label"],
                    "steps": [r["steps"] for r in m["rows"]],
                    "dt_s": [r["dt_s"] for r in m["rows"]],
                    "cpu_s": [r["seconds"] for r in m["rows"]],
                    "_key": k,
                }
            )
            for k, m in wp["methods"].items()
        ],
        ignore_index=True,
    )
    fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(7.0, 7.5))
    fits = _power_law_panel(
        ax1,
        nodes,
        "nodes",
        "cpu_s_per_step",
        64,
        "implementation",
        "N",
        lambda key: sc["nodes"]["exponent_seconds_per_step"][key]["nodes_ge_64"],
    )
    ax1.set_xscale("log", base=2)
    ax1.set_xlabel("nodes N")
    ax1.set_ylabel("CPU time per step (s)")
    ax1.set_title(f"cost per step, dt {sc['nodes']['dt_s']:.3g} s")
    ax1.legend(loc="upper center", bbox_to_anchor=(0.5, -0.22), ncols=2)
    fits += _power_law_panel(
        ax2,
        steps,
        "steps",
        "cpu_s",
        500,
        "method",
        "steps",
        lambda key: sc["steps"]["exponent_seconds_per_run"][key],
    )
    ax2.set_xlabel("time steps per run")
    ax2.set_ylabel("CPU time per run (s)")
    ax2.set_title(f"cost per run, {sc['steps']['nodes']} nodes")
    ax2.legend(loc="upper center", bbox_to_anchor=(0.5, -0.22))
    return fig, {
        "nodes": nodes.drop(columns="_key"),
        "steps": steps.drop(columns="_key"),
        "fits": pd.DataFrame(fits),
    }
