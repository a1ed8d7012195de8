"""Tables (display strings) and figures ``(fig, data)`` of the performance appendix, from the
parsed ``benchmarks/results.json``. An error (relative) of exactly zero (the reference) or of a run
that is not valid is not drawn (NaN in ``data``)."""

from __future__ import annotations

import math

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

from ._common import FIG_WIDTH_IN, STYLES

#: The performance targets (chosen criteria): one converged run of the default scheme, the
#: default scheme's runs behind Figs. 4 and 5, and the speed-up over the plain-Python baseline.
TARGET_RUN_S, TARGET_SWEEP_S, TARGET_SPEEDUP, TOL = 0.050, 3.0, 100.0, 1e-3
_TARGETS = (
    "one converged run (0.1 % in depth and mass loss), default scheme",
    "the default scheme's runs behind Figs. 4 and 5",
    "speed-up of the paper scheme over the plain-Python baseline, same numerics",
)
_NAME = {
    "paper": "paper's scheme",
    "godunov": "Godunov scheme",
    "baseline": "plain-Python baseline",
}


def _sig(x: float, n: int = 2) -> str:
    """``x`` to ``n`` significant digits in fixed notation (``x`` >= 1e-4)."""
    if x >= 10**n:
        return f"{round(x, n - 1 - math.floor(math.log10(x))):,.0f}"
    return f"{x:#.{n}g}".rstrip(".")


def _t(seconds: float) -> str:  # in ms below 0.1 s
    return f"{_sig(1e3 * seconds)} ms" if seconds < 0.1 else f"{_sig(seconds)} s"


def check_errors(results: dict) -> dict:
    """The default run's worst relative errors at the check points and whether all were valid."""
    points = results["spatial"]
    worst = {q: max(p[q + "_error"] for p in points) for q in ("depth_m", "mass_loss")}
    return worst | {"points": len(points), "valid": all(p["valid"] for p in points)}


def targets(results: dict) -> pd.DataFrame:
    err, cpu, sweep = check_errors(results), results["single_run"]["cpu_s"], results["sweeps"]
    run, speedup, sweep = cpu["godunov"], cpu["baseline"] / cpu["paper"], sweep["cpu_s"]["godunov"]
    converged = err["valid"] and max(err["depth_m"], err["mass_loss"]) <= TOL
    rows = [
        (f"<= {_t(TARGET_RUN_S)}", _t(run), converged and run <= TARGET_RUN_S),
        (f"<= {_t(TARGET_SWEEP_S)}", _t(sweep), sweep <= TARGET_SWEEP_S),
        (f">= {TARGET_SPEEDUP:.0f}x", f"{_sig(speedup, 3)}x", speedup >= TARGET_SPEEDUP),
    ]
    rows = [(what, *r[:2], "met" if r[2] else "missed") for what, r in zip(_TARGETS, rows)]
    return pd.DataFrame(rows, columns=["target", "limit", "measured", "verdict"])


def speed_table(results: dict) -> pd.DataFrame:
    """CPU time of one run of case 3 at 1000 m/s and of the sweeps behind Figs. 4 and 5."""
    s, sw = results["single_run"], results["sweeps"]
    cpu, same = s["cpu_s"], f"dt {_sig(1e6 * s['paper_dt_s'])} µs, {s['nodes']} nodes"
    rows = [("baseline (plain Python)", same, s["steps"]["baseline"], _t(cpu["baseline"]), "1")]
    for k, numerics in (("paper", same), ("godunov", "its defaults")):
        ratio = _sig(cpu["baseline"] / cpu[k], 3)
        rows.append((f"{_NAME[k]} (scheme='{k}')", numerics, s["steps"][k], _t(cpu[k]), ratio))
    for k in ("paper", "godunov"):
        what = f"{_NAME[k]}: Figs. 4-5 sweeps, {sw['runs'][k]} runs"
        rows.append((what, "its defaults", "", _t(sw["cpu_s"][k]), ""))
    return pd.DataFrame(rows, columns=["what", "numerics", "steps", "CPU time", "speed-up"])


def cold_start_table(results: dict) -> pd.DataFrame:
    """Times of a fresh process, with an empty and a filled numba cache."""
    columns = ["scheme", "import", "first call, empty cache", "its CPU time", "cache filled"]
    rows = []
    for k, c in results["cold_start"].items():
        empty, filled = c["empty_cache"], c["filled_cache"]
        times = (empty["import_s"], empty["first_call_s"], empty["first_call_cpu_s"])
        times += (filled["first_call_s"], empty["second_call_s"])
        rows.append((_NAME[k], *map(_t, times)))
    return pd.DataFrame(rows, columns=[*columns, "second"])


def spatial_point(results: dict) -> dict:
    return next(p for p in results["spatial"] if (p["case"], p["velocity_m_s"]) == (3, 1000.0))


def order_table(results: dict) -> pd.DataFrame:
    """Observed orders of convergence in dt (at 128 nodes) and in the node count (default scheme)."""

    def cell(ref):
        order = "n/a" if ref["order"] is None else f"{ref['order']:.2f}"
        return order if ref["status"] == "asymptotic" else f"{order} ({ref['status']})"

    refs = [(k, "dt", m["reference"]) for k, m in results["work_precision"].items()]
    refs.append(("godunov", "nodes", spatial_point(results)["reference"]))
    rows = [(_NAME[k], by, cell(r["depth_m"]), cell(r["mass_loss"])) for k, by, r in refs]
    return pd.DataFrame(rows, columns=["scheme", "refined", "depth", "mass loss"])


def fig_work_precision(results: dict):
    """Relative errors against CPU time per run over dt (128 nodes); open symbols: default runs."""
    frames = []
    for k, m in results["work_precision"].items():
        rows = pd.DataFrame([*m["rows"], {**m["default"], "dt_s": np.nan}]).assign(scheme=k)
        frames.append(rows.assign(default=rows["dt_s"].isna()))
    data = pd.concat(frames, ignore_index=True)
    for q in ("depth_m_error", "mass_loss_error"):
        data[q] = data[q].where((data[q] > 0) & data["valid"])
    fig, axes = plt.subplots(1, 2, figsize=(FIG_WIDTH_IN, 4.6), sharex=True, sharey=True)
    for ax, q, title in zip(axes, ("depth_m_error", "mass_loss_error"), ("depth", "mass loss")):
        for k, d in data.groupby("scheme", sort=False):
            colour, marker = STYLES[k]["color"], STYLES[k]["marker"] or "o"
            series = d[~d["default"]]
            ax.loglog(series["cpu_s"], series[q], marker=marker, color=colour, label=_NAME[k])
            dd = d[d["default"]]
            ax.loglog(dd["cpu_s"], dd[q], marker=marker, ms=11, ls="none", mfc="none", mec=colour)
        ax.axhline(TOL, color="k", ls="--", lw=1)
        ax.set(xlabel="CPU time per run (s)", title=f"error in {title}")
    axes[0].set_ylabel("relative error")
    handles, labels = axes[0].get_legend_handles_labels()
    handles.append(plt.Line2D([], [], marker="o", ls="none", ms=11, mfc="none", mec="k"))
    handles.append(plt.Line2D([], [], color="k", ls="--", lw=1))
    fig.legend(handles, [*labels, "default run", "0.1 %"], loc="outside lower center", ncols=2)
    return fig, data


def fig_spatial(results: dict):
    """Default scheme's relative errors against the node count; mass loss also vs Eq. (4)."""
    point = spatial_point(results)
    data = pd.DataFrame(point["rows"])
    data["mass_loss_error_vs_exact"] = (data["mass_loss"] / point["mass_loss_exact"] - 1).abs()
    drawn = ("depth_m_error", "mass_loss_error", "mass_loss_error_vs_exact")
    for q in drawn:
        data[q] = data[q].where((data[q] > 0) & data["valid"])
    fig, ax = plt.subplots(figsize=(FIG_WIDTH_IN, 4.3))
    styles = zip(drawn, ("o-", "s-", "v:"), ("depth", "mass loss", "mass loss vs Eq. (4)"))
    for q, fmt, label in styles:
        ax.loglog(data["nodes"], data[q], fmt, label=label)
    ax.axhline(TOL, color="k", ls="--", lw=1, label="0.1 %")
    ax.set_xscale("log", base=2)
    ax.set(xlabel="radial cells (nodes)", ylabel="relative error")
    ax.legend()
    return fig, data


def scaling_table(results: dict) -> pd.DataFrame:
    """Least-squares exponents of the CPU time per step in nodes and per run in steps."""
    sc, wp = results["scaling"], results["work_precision"]
    rows = []
    for k, scale in sc.items():
        per_step = next(r["cpu_s_per_step"] for r in scale["rows"] if r["nodes"] == 128)
        steps = f"{wp[k]['steps_exponent']:.2f}" if k in wp else "not measured"
        rows.append((_NAME[k], f"{scale['nodes_exponent']:.2f}", steps, _sig(1e9 * per_step / 128)))
    columns = ["in nodes", "in steps", "ns per node and step (128 nodes)"]
    return pd.DataFrame(rows, columns=["implementation", *columns])
