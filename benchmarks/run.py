"""Benchmarks of the solver (issue 6): speed against a plain-Python transcription, work-precision, scaling.

Run with ``make bench`` (or ``.venv/bin/python benchmarks/run.py``). Writes
``benchmarks/results.json`` and prints a summary table. Every run time is the CPU time
(``time.process_time``) of one run of this single-threaded process, the median of repeated runs
with the garbage collector off (as :mod:`timeit` does); runs shorter than ``MIN_REPEAT_S`` are
repeated inside one measurement and averaged (as ``timeit.autorange``). CPU time does not count
the time the process waits for a core while other jobs run, so it is the cost of the code itself;
on an idle machine it equals the wall-clock time, which is recorded alongside (``wall_*``).
Compile times are wall-clock times.

Sections (all for the paper's case 3 at 1000 m/s with abrasion unless said otherwise):

1. compile: the first call of each scheme in this process (numba cache as found on disk), and a
   fresh interpreter with an empty numba cache (the true compile time).
2. single run: ``scheme="paper"`` at the default numerics against ``benchmarks/baseline.py`` at
   identical numerics, alternating, and the default scheme at its own defaults.
3. sweep: the runs behind Figs. 4 and 5 (cases 3 and 5, 25 velocities 200-1500 m/s, with and
   without abrasion) with ``rp.sweep``, for both schemes at their defaults.
4. work-precision: error in depth and mass loss against time per run over a range of dt at 128
   nodes, for the paper scheme and the default scheme with Euler and midpoint integration,
   against a Richardson-extrapolated reference (in dt) of each; spatial convergence of the
   default scheme over 16..512 nodes against a reference extrapolated in the node count.
5. scaling: cost per step against the node count, cost per run against the number of steps.
6. targets: converged run <= 50 ms, Figs. 4-5 sweep <= 3 s, >= 100x faster than the baseline.
"""

from __future__ import annotations

import gc
import json
import math
import os
import platform
import subprocess
import sys
import tempfile
import time
from importlib import metadata
from pathlib import Path

import numpy as np

import replicate as rp
from replicate.cases import case
from replicate.procedure import DEFAULT_DT

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
import baseline

OUT = HERE / "results.json"
REPEATS = 5                      # repeats of every timing (median)
MIN_REPEAT_S = 0.1               # a timed repeat lasts at least this long (short runs are looped)
CASE, VELOCITY = 3, 1000.0       # the single-run benchmark: m/s
SWEEP_V = np.linspace(200.0, 1500.0, 25)
WP_NODES = 128
DT_PAPER = [DEFAULT_DT["paper"] * 2.0**k for k in range(5, -3, -1)]      # 8e-6 .. 6.25e-8 s
DT_GODUNOV = [DEFAULT_DT["godunov"] * 2.0**k for k in range(4, -9, -1)]  # 1.6e-4 .. 3.9e-8 s
SPACE_NODES = [16, 32, 64, 128, 256, 512]
SPACE_DT = 2.5e-7
SCALE_NODES = [16, 32, 64, 128, 256, 512, 1024]
SCALE_NODES_BASELINE = [16, 32, 64, 128, 256]
SCALE_DT = 1e-6
CHECK_POINTS = [(3, 200.0), (3, 1000.0), (3, 1500.0), (5, 200.0), (5, 1000.0), (5, 1500.0)]
TOL = 1e-3                       # "converged": 0.1 % in depth and mass loss
TARGET_RUN_S, TARGET_SWEEP_S, TARGET_RATIO = 0.050, 3.0, 100.0


# ---------------------------------------------------------------- timing helpers

def _once(fn):
    gc_was = gc.isenabled()
    gc.disable()
    try:
        w, c = time.perf_counter(), time.process_time()
        out = fn()
        return time.perf_counter() - w, time.process_time() - c, out
    finally:
        if gc_was:
            gc.enable()


def _loops(fn, min_s=MIN_REPEAT_S):
    """Number of calls per timed repeat so that a repeat lasts at least ``min_s``."""
    _, cpu, _ = _once(fn)
    return max(1, math.ceil(min_s / max(cpu, 1e-9))) if cpu < min_s else 1


def measure(fn, repeats=REPEATS, loops=None):
    """Seconds per call of ``fn``: the median CPU time ``s``, the median wall time ``wall_s``, samples."""
    loops = _loops(fn) if loops is None else loops
    walls, cpus = [], []
    for _ in range(repeats):
        w, c = _timed_loop(fn, loops)
        walls.append(w)
        cpus.append(c)
    return {"s": float(np.median(cpus)), "wall_s": float(np.median(walls)), "samples_s": cpus,
            "wall_samples_s": walls, "loops": loops}


def _timed_loop(fn, loops):
    gc_was = gc.isenabled()
    gc.disable()
    try:
        w, c = time.perf_counter(), time.process_time()
        for _ in range(loops):
            fn()
        return (time.perf_counter() - w) / loops, (time.process_time() - c) / loops
    finally:
        if gc_was:
            gc.enable()


# ---------------------------------------------------------------- numerics helpers

def richardson(values, ratio=2.0, formal=None):
    """Extrapolate the last three of a sequence refined by ``ratio`` each; returns (ref, order, note).

    The observed order is log(d1/d2)/log(ratio) of the successive differences d1 (coarse pair) and
    d2 (fine pair). If the differences do not shrink monotonically or the order is outside
    [0.5, 4] (round-off, non-asymptotic), the finest value is returned with order None
    (or extrapolated with ``formal`` if given).
    """
    f4, f2, f1 = values[-3:]
    d1, d2 = f4 - f2, f2 - f1
    if d2 != 0.0 and d1 / d2 > 1.0:
        order = math.log(d1 / d2) / math.log(ratio)
        if 0.5 <= order <= 4.0:
            return f1 - d2 / (ratio**order - 1.0), order, "observed order"
    if formal is not None:
        return f1 - d2 / (ratio**formal - 1.0), None, f"no asymptotic order; formal order {formal} used"
    return f1, None, "no asymptotic order; finest value used"


def rel_err(x, ref):
    return abs(x - ref) / abs(ref)


def fit_exponent(x, y):
    """Least-squares slope of log y against log x."""
    return float(np.polyfit(np.log(x), np.log(y), 1)[0])


# ---------------------------------------------------------------- machine

def machine():
    cpu = "unknown"
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    versions = {}
    for pkg in ("numpy", "numba", "pandas", "llvmlite", "replicate"):
        try:
            versions[pkg] = metadata.version(pkg)
        except metadata.PackageNotFoundError:
            versions[pkg] = None
    return {
        "cpu_model": cpu,
        "cores": os.cpu_count(),
        "cores_available": len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else None,
        "python": platform.python_version(),
        "platform": platform.platform(),
        "versions": versions,
        "load_average_start": list(os.getloadavg()),
    }


COLD_SCRIPT = r"""
import json, time
t0 = time.perf_counter()
import replicate as rp
from replicate.cases import case
t1 = time.perf_counter()
c = case(3)
out = {"import_s": t1 - t0}
for scheme in ("paper", "godunov"):
    a = time.perf_counter()
    rp.simulate(c.projectile, c.target, 1000.0, forcing=c.forcing, scheme=scheme)
    b = time.perf_counter()
    rp.simulate(c.projectile, c.target, 1000.0, forcing=c.forcing, scheme=scheme)
    out[scheme + "_first_call_s"] = b - a
    out[scheme + "_second_call_s"] = time.perf_counter() - b
print(json.dumps(out))
"""


def cold_compile():
    """First calls in a fresh interpreter whose numba cache directory is empty."""
    with tempfile.TemporaryDirectory() as cache:
        env = dict(os.environ, NUMBA_CACHE_DIR=cache)
        done = subprocess.run([sys.executable, "-c", COLD_SCRIPT], env=env, capture_output=True,
                              text=True, check=True)
    return json.loads(done.stdout.strip().splitlines()[-1])


# ---------------------------------------------------------------- benchmarks

def sim(c, v, scheme, abrasion=True, **numerics):
    return rp.simulate(c.projectile, c.target, v, forcing=c.forcing, abrasion=abrasion, scheme=scheme,
                       numerics=rp.Numerics(**numerics))


def bench_first_calls(c3):
    out = {}
    for scheme in ("paper", "godunov"):
        w, _, _ = _once(lambda scheme=scheme: sim(c3, VELOCITY, scheme))
        out[scheme] = w
    return out


def bench_single(c3):
    defaults = rp.Numerics()
    dt_paper = DEFAULT_DT["paper"]
    pkg = lambda: sim(c3, VELOCITY, "paper")
    base = lambda: baseline.simulate(
        c3.projectile, c3.target, VELOCITY, forcing=c3.forcing, abrasion=True, dt=dt_paper,
        nodes=defaults.nodes, t_max=defaults.t_max, max_steps=defaults.max_steps)
    god = lambda: sim(c3, VELOCITY, "godunov")
    loops = {name: _loops(f) for name, f in (("paper", pkg), ("baseline", base), ("godunov", god))}
    samples = {"paper": [], "baseline": [], "godunov": []}               # CPU time
    walls = {"paper": [], "baseline": [], "godunov": []}
    for _ in range(REPEATS):                                               # alternate
        for name, f in (("paper", pkg), ("baseline", base), ("godunov", god)):
            w, cp = _timed_loop(f, loops[name])
            walls[name].append(w)
            samples[name].append(cp)
    r_pkg, r_base, r_god = pkg(), base(), god()
    med = {k: float(np.median(s)) for k, s in samples.items()}
    wmed = {k: float(np.median(s)) for k, s in walls.items()}
    pair_ratios = [b / p for b, p in zip(samples["baseline"], samples["paper"])]
    return {
        "case": CASE, "velocity_m_s": VELOCITY, "abrasion": True,
        "paper_numerics": {"dt_s": dt_paper, "nodes": defaults.nodes},
        "godunov_numerics": {"dt_s": DEFAULT_DT["godunov"], "nodes": defaults.nodes,
                             "integrator": defaults.integrator, "cfl": defaults.cfl},
        "package_paper_s": med["paper"], "baseline_s": med["baseline"], "godunov_s": med["godunov"],
        "ratio_baseline_to_paper": med["baseline"] / med["paper"],
        "ratio_median_of_pairs": float(np.median(pair_ratios)),
        "ratio_baseline_to_godunov": med["baseline"] / med["godunov"],
        "wall_s": wmed, "ratio_baseline_to_paper_wall": wmed["baseline"] / wmed["paper"],
        "samples_s": samples, "wall_samples_s": walls, "loops": loops,
        "steps": {"paper": r_pkg.steps, "baseline": r_base.steps, "godunov": r_god.steps},
        "depth_m": {"paper": r_pkg.depth, "baseline": r_base.depth, "godunov": r_god.depth},
        "mass_loss": {"paper": r_pkg.mass_loss, "baseline": r_base.mass_loss, "godunov": r_god.mass_loss},
        "agreement_rel": {"depth": rel_err(r_base.depth, r_pkg.depth),
                          "mass_loss": rel_err(r_base.mass_loss, r_pkg.mass_loss)},
    }


def bench_sweep():
    cases = [case(3), case(5)]

    def run_all(scheme):
        for c in cases:
            for abrasion in (True, False):
                rp.sweep(c.projectile, c.target, SWEEP_V, forcing=c.forcing, abrasion=abrasion,
                         scheme=scheme)

    out = {"runs": len(cases) * len(SWEEP_V) * 2, "cases": [3, 5],
           "velocities_m_s": [float(SWEEP_V[0]), float(SWEEP_V[-1]), len(SWEEP_V)],
           "abrasion": [True, False]}
    for scheme in ("godunov", "paper"):
        m = measure(lambda scheme=scheme: run_all(scheme), loops=1)
        out[scheme + "_s"] = m["s"]
        out[scheme + "_wall_s"] = m["wall_s"]
        out[scheme + "_samples_s"] = m["samples_s"]
    return out


def _series(c3, scheme, dts, integrator="midpoint"):
    rows = []
    for dt in dts:
        kw = {"dt": dt, "nodes": WP_NODES}
        if scheme == "godunov":
            kw["integrator"] = integrator
        res = sim(c3, VELOCITY, scheme, **kw)
        m = measure(lambda kw=kw: sim(c3, VELOCITY, scheme, **kw))
        rows.append({"dt_s": dt, "steps": res.steps, "seconds": m["s"], "depth_m": res.depth,
                     "mass_loss": res.mass_loss, "reason": res.reason})
    return rows


def _with_errors(rows, formal, key="dt_s"):
    ref = {}
    for q in ("depth_m", "mass_loss"):
        values = [r[q] for r in rows]
        value, order, note = richardson(values, formal=formal)
        ref[q] = {"value": value, "observed_order": order, "note": note}
    for r in rows:
        r["depth_error"] = rel_err(r["depth_m"], ref["depth_m"]["value"])
        r["mass_loss_error"] = rel_err(r["mass_loss"], ref["mass_loss"]["value"])
    return ref


def _fitted_order(rows, x="dt_s", q="depth_error", last=6):
    """Order of convergence from the slope of log(error) against log(x) over the ``last`` finest
    levels with a non-zero error (the finest level, whose error is set by the extrapolation, is
    left out); positive when the error falls as dt falls or as the node count grows."""
    pts = [(r[x], r[q]) for r in rows[-last - 1:-1] if r[q] > 0]
    if len(pts) < 3:
        return None
    slope = fit_exponent([p[0] for p in pts], [p[1] for p in pts])
    return slope if x == "dt_s" else -slope


def bench_work_precision(c3, c3_exact_ml):
    methods = {
        "paper": ("paper scheme (Euler-type)", "paper", DT_PAPER, "midpoint", 1),
        "godunov_euler": ("godunov, Euler", "godunov", DT_GODUNOV, "euler", 1),
        "godunov_midpoint": ("godunov, midpoint (default)", "godunov", DT_GODUNOV, "midpoint", 2),
    }
    out = {"case": CASE, "velocity_m_s": VELOCITY, "nodes": WP_NODES, "methods": {}}
    for key, (label, scheme, dts, integ, formal) in methods.items():
        rows = _series(c3, scheme, dts, integ)
        ref = _with_errors(rows, formal)
        default_dt = DEFAULT_DT[scheme]
        out["methods"][key] = {
            "label": label, "scheme": scheme, "integrator": integ if scheme == "godunov" else None,
            "default_dt_s": default_dt, "rows": rows, "reference": ref,
            "fitted_order": {"depth": _fitted_order(rows), "mass_loss": _fitted_order(rows, q="mass_loss_error")},
            "cheapest_within_tol": _cheapest(rows),
        }
    out["mass_loss_exact"] = c3_exact_ml
    return out


def _cheapest(rows):
    ok = [r for r in rows if r["depth_error"] <= TOL and r["mass_loss_error"] <= TOL]
    if not ok:
        return None
    best = min(ok, key=lambda r: r["seconds"])
    return {"dt_s": best["dt_s"], "seconds": best["seconds"], "steps": best["steps"],
            "depth_error": best["depth_error"], "mass_loss_error": best["mass_loss_error"]}


def space_reference(c, v, abrasion=True):
    """Depth and mass loss of the default scheme extrapolated in the node count (dt = SPACE_DT)."""
    rows = []
    for n in SPACE_NODES[-3:]:
        res = sim(c, v, "godunov", abrasion=abrasion, dt=SPACE_DT, nodes=n)
        rows.append({"nodes": n, "depth_m": res.depth, "mass_loss": res.mass_loss})
    return {q: richardson([r[q] for r in rows], formal=1)[0] for q in ("depth_m", "mass_loss")}


def bench_space(c3, c3_exact_ml):
    rows = []
    for n in SPACE_NODES:
        kw = {"dt": SPACE_DT, "nodes": n}
        res = sim(c3, VELOCITY, "godunov", **kw)
        m = measure(lambda kw=kw: sim(c3, VELOCITY, "godunov", **kw), repeats=3)
        rows.append({"nodes": n, "steps": res.steps, "seconds": m["s"], "depth_m": res.depth,
                     "mass_loss": res.mass_loss})
    ref = {}
    for q in ("depth_m", "mass_loss"):
        value, order, note = richardson([r[q] for r in rows])
        ref[q] = {"value": value, "observed_order": order, "note": note}
    for r in rows:
        r["depth_error"] = rel_err(r["depth_m"], ref["depth_m"]["value"])
        r["mass_loss_error"] = rel_err(r["mass_loss"], ref["mass_loss"]["value"])
        r["mass_loss_error_vs_exact"] = rel_err(r["mass_loss"], c3_exact_ml)
    return {"case": CASE, "velocity_m_s": VELOCITY, "scheme": "godunov", "integrator": "midpoint",
            "dt_s": SPACE_DT, "rows": rows, "reference": ref,
            "fitted_order": {"depth": _fitted_order(rows, x="nodes", last=len(rows) - 1)},
            "mass_loss_exact": c3_exact_ml}


def bench_convergence_check():
    """Default-numerics runs of the default scheme against references extrapolated in space."""
    points = []
    for n, v in CHECK_POINTS:
        c = case(n)
        ref = space_reference(c, v)
        res = sim(c, v, "godunov")
        points.append({"case": n, "velocity_m_s": v, "abrasion": True, "depth_m": res.depth,
                       "mass_loss": res.mass_loss, "depth_ref_m": ref["depth_m"],
                       "mass_loss_ref": ref["mass_loss"],
                       "depth_error": rel_err(res.depth, ref["depth_m"]),
                       "mass_loss_error": rel_err(res.mass_loss, ref["mass_loss"])})
    for n in (3, 5):                    # rigid runs against the exact rigid-body depth
        c = case(n)
        res = sim(c, 1500.0, "godunov", abrasion=False)
        exact = rp.rigid_depth(c.projectile, c.forcing, 1500.0)
        points.append({"case": n, "velocity_m_s": 1500.0, "abrasion": False, "depth_m": res.depth,
                       "mass_loss": res.mass_loss, "depth_ref_m": exact, "mass_loss_ref": 0.0,
                       "depth_error": rel_err(res.depth, exact), "mass_loss_error": abs(res.mass_loss)})
    return {"points": points, "max_depth_error": max(p["depth_error"] for p in points),
            "max_mass_loss_error": max(p["mass_loss_error"] for p in points),
            "reference": f"godunov extrapolated in nodes {SPACE_NODES[-3:]} at dt {SPACE_DT:g} s; "
                         "rigid: rp.rigid_depth"}


def bench_scaling(c3, wp):
    nodes = {}
    for scheme in ("godunov", "paper"):
        rows = []
        for n in SCALE_NODES:
            res = sim(c3, VELOCITY, scheme, dt=SCALE_DT, nodes=n)
            m = measure(lambda s=scheme, n=n: sim(c3, VELOCITY, s, dt=SCALE_DT, nodes=n), repeats=3)
            rows.append({"nodes": n, "steps": res.steps, "seconds": m["s"],
                         "seconds_per_step": m["s"] / res.steps})
        nodes[scheme] = rows
    rows = []
    for n in SCALE_NODES_BASELINE:
        f = lambda n=n: baseline.simulate(c3.projectile, c3.target, VELOCITY, forcing=c3.forcing,
                                      dt=SCALE_DT, nodes=n)
        res = f()
        m = measure(f, repeats=3, loops=1)
        rows.append({"nodes": n, "steps": res.steps, "seconds": m["s"],
                     "seconds_per_step": m["s"] / res.steps})
    nodes["baseline"] = rows
    big = lambda rs: [r for r in rs if r["nodes"] >= 64]
    node_exp = {k: {"all": fit_exponent([r["nodes"] for r in rs], [r["seconds_per_step"] for r in rs]),
                    "nodes_ge_64": fit_exponent([r["nodes"] for r in big(rs)],
                                                [r["seconds_per_step"] for r in big(rs)])}
                for k, rs in nodes.items()}
    steps_exp = {}
    for key, meth in wp["methods"].items():
        rs = [r for r in meth["rows"] if r["steps"] >= 500]
        steps_exp[key] = fit_exponent([r["steps"] for r in rs], [r["seconds"] for r in rs])
    return {"nodes": {"dt_s": SCALE_DT, "rows": nodes, "exponent_seconds_per_step": node_exp},
            "steps": {"nodes": WP_NODES, "source": "work_precision rows with >= 500 steps",
                      "exponent_seconds_per_run": steps_exp}}


def targets(single, sweep, check):
    run_s = single["godunov_s"]
    converged = check["max_depth_error"] <= TOL and check["max_mass_loss_error"] <= TOL
    return [
        {"name": "converged_run", "description": "one converged run (0.1 % in depth and mass loss "
         "against the extrapolated reference) in at most 50 ms: default scheme at its defaults, "
         "case 3 at 1000 m/s", "value": run_s, "limit": TARGET_RUN_S, "unit": "s",
         "max_depth_error": check["max_depth_error"], "max_mass_loss_error": check["max_mass_loss_error"],
         "converged": converged, "met": bool(converged and run_s <= TARGET_RUN_S)},
        {"name": "sweep", "description": "the Figs. 4-5 sweep (100 runs, rp.sweep, default scheme and "
         "numerics) in at most 3 s", "value": sweep["godunov_s"], "limit": TARGET_SWEEP_S, "unit": "s",
         "met": bool(sweep["godunov_s"] <= TARGET_SWEEP_S)},
        {"name": "speedup", "description": "at least 100x faster than the plain-Python baseline at "
         "identical numerics (scheme='paper', default dt and nodes)",
         "value": single["ratio_baseline_to_paper"], "limit": TARGET_RATIO, "unit": "x",
         "met": bool(single["ratio_baseline_to_paper"] >= TARGET_RATIO)},
    ]


# ---------------------------------------------------------------- report

def _row(*cells):
    return "| " + " | ".join(str(c) for c in cells) + " |"


def _head(*cells):
    return [_row(*cells), "|" + "---|" * len(cells)]


def table(res):
    """The summary printed by ``make bench`` (and copied to benchmarks/README.md), as Markdown."""
    s, sw, wp, sp, sc = (res["single_run"], res["sweep"], res["work_precision"], res["spatial"],
                         res["scaling"])
    mach, ver, comp = res["machine"], res["machine"]["versions"], res["compile"]

    def ms(x):
        return f"{1e3 * x:.3g} ms"

    def fmt(x):
        return "n/a" if x is None else f"{x:.2f}"

    pn, gn, wall = s["paper_numerics"], s["godunov_numerics"], s["wall_s"]
    paper_num = f"dt {pn['dt_s']:.3g} s, {pn['nodes']} nodes"
    lines = [
        (f"Machine: {mach['cpu_model']}, {mach['cores']} cores, Python {mach['python']}, "
         f"numpy {ver['numpy']}, numba {ver['numba']}, pandas {ver['pandas']}"),
        (f"Load average at start/end: {mach['load_average_start'][0]:.2f} / "
         f"{mach['load_average_end'][0]:.2f}"),
        "",
        (f"Single run, case {s['case']} at {s['velocity_m_s']:.0f} m/s, with abrasion "
         f"(median of {REPEATS}, alternating)"),
        *_head("what", "numerics", "CPU s per run", "wall s per run"),
        _row("baseline (plain Python)", paper_num, f"{s['baseline_s']:.3g} s",
             f"{wall['baseline']:.3g} s"),
        _row("package, scheme='paper'", paper_num, ms(s["package_paper_s"]), ms(wall["paper"])),
        _row("package, scheme='godunov' (default)",
             f"dt <= {gn['dt_s']:.3g} s, {gn['nodes']} nodes, {gn['integrator']}",
             ms(s["godunov_s"]), ms(wall["godunov"])),
        _row("ratio baseline / paper (identical numerics)", "",
             f"{s['ratio_baseline_to_paper']:.1f}x (median of pairs "
             f"{s['ratio_median_of_pairs']:.1f}x)", f"{s['ratio_baseline_to_paper_wall']:.1f}x"),
        _row("ratio baseline / godunov (each at its defaults)", "",
             f"{s['ratio_baseline_to_godunov']:.0f}x", ""),
        _row("baseline vs package (paper): relative difference", "",
             f"depth {s['agreement_rel']['depth']:.1e}, "
             f"mass loss {s['agreement_rel']['mass_loss']:.1e}", ""),
        "",
        "First calls (compile or cache load), wall time",
        *_head("what", "s"),
        _row("first call in this process, paper / godunov (numba cache as found)",
             f"{comp['first_call_s']['paper']:.3g} / {comp['first_call_s']['godunov']:.3g}"),
        _row("fresh interpreter, empty numba cache: import replicate",
             f"{comp['cold']['import_s']:.3g}"),
        _row("fresh interpreter, empty numba cache: first call paper / godunov",
             f"{comp['cold']['paper_first_call_s']:.3g} / {comp['cold']['godunov_first_call_s']:.3g}"),
        "",
        (f"Figs. 4-5 sweep: {sw['runs']} runs (cases 3, 5; {sw['velocities_m_s'][2]} velocities "
         f"{sw['velocities_m_s'][0]:.0f}-{sw['velocities_m_s'][1]:.0f} m/s; with and without "
         "abrasion), rp.sweep, defaults"),
        *_head("scheme", f"CPU s (median of {REPEATS})", "wall s"),
        _row("godunov", f"{sw['godunov_s']:.3g}", f"{sw['godunov_wall_s']:.3g}"),
        _row("paper", f"{sw['paper_s']:.3g}", f"{sw['paper_wall_s']:.3g}"),
        "",
        (f"Work-precision, case {wp['case']} at {wp['velocity_m_s']:.0f} m/s, {wp['nodes']} nodes "
         "(relative error against the Richardson-extrapolated reference in dt)"),
        *_head("method", "dt (s)", "steps", "CPU time per run", "depth error", "mass-loss error"),
    ]
    for meth in wp["methods"].values():
        for r in meth["rows"]:
            lines.append(_row(meth["label"], f"{r['dt_s']:.3g}", r["steps"], ms(r["seconds"]),
                              f"{r['depth_error']:.2e}", f"{r['mass_loss_error']:.2e}"))
    lines += ["", *_head("method", "observed order (depth, mass loss)",
                         "fitted order (depth, mass loss)", "cheapest run within 0.1 %")]
    for meth in wp["methods"].values():
        ch, ref, fit = meth["cheapest_within_tol"], meth["reference"], meth["fitted_order"]
        cheap = "none" if ch is None else f"dt {ch['dt_s']:.3g} s: {ms(ch['seconds'])}"
        lines.append(_row(meth["label"],
                          f"{fmt(ref['depth_m']['observed_order'])}, "
                          f"{fmt(ref['mass_loss']['observed_order'])}",
                          f"{fmt(fit['depth'])}, {fmt(fit['mass_loss'])}", cheap))
    lines += ["", (f"Spatial convergence of godunov (midpoint, dt {sp['dt_s']:.3g} s), reference "
              "extrapolated in nodes"),
              *_head("nodes", "steps", "CPU time per run", "depth error", "mass-loss error",
                     "mass-loss error vs exact law")]
    for r in sp["rows"]:
        lines.append(_row(r["nodes"], r["steps"], ms(r["seconds"]), f"{r['depth_error']:.2e}",
                          f"{r['mass_loss_error']:.2e}", f"{r['mass_loss_error_vs_exact']:.2e}"))
    lines.append(f"Observed order in nodes: depth {fmt(sp['reference']['depth_m']['observed_order'])} "
                 f"(fit {fmt(sp['fitted_order']['depth'])}), mass loss "
                 f"{fmt(sp['reference']['mass_loss']['observed_order'])} "
                 f"({sp['reference']['mass_loss']['note']})")
    ne, se = sc["nodes"]["exponent_seconds_per_step"], sc["steps"]["exponent_seconds_per_run"]
    lines += ["", (f"Scaling (cost per step against nodes at dt {sc['nodes']['dt_s']:.3g} s; cost per "
              f"run against steps at {sc['steps']['nodes']} nodes)"),
              *_head("what", "exponent (all sizes)", "exponent (>= 64 nodes)")]
    for k, e in ne.items():
        lines.append(_row(f"s/step vs nodes: {k}", f"{e['all']:.2f}", f"{e['nodes_ge_64']:.2f}"))
    for k, e in se.items():
        lines.append(_row(f"s/run vs steps: {wp['methods'][k]['label']}", f"{e:.2f}", ""))
    by = {k: {r["nodes"]: r["seconds_per_step"] for r in rs} for k, rs in sc["nodes"]["rows"].items()}
    lines += ["", *_head("nodes", *(f"{k} s/step" for k in by))]
    for n in SCALE_NODES:
        lines.append(_row(n, *(f"{by[k][n]:.3g}" if n in by[k] else "" for k in by)))
    cc = res["convergence_check"]
    lines += ["", ("Convergence of the default scheme at its defaults (against references "
              "extrapolated in nodes; rigid: exact)"),
              *_head("case", "velocity (m/s)", "abrasion", "depth error", "mass-loss error")]
    for p in cc["points"]:
        lines.append(_row(p["case"], f"{p['velocity_m_s']:.0f}", p["abrasion"],
                          f"{p['depth_error']:.2e}", f"{p['mass_loss_error']:.2e}"))
    lines += ["", "Targets (CPU times)", *_head("target", "value", "limit", "verdict")]
    for t in res["targets"]:
        if t["unit"] == "x":
            val, lim = f"{t['value']:.1f}x", f">= {t['limit']:g}x"
        else:
            val, lim = f"{t['value']:.3g} {t['unit']}", f"{t['limit']:g} {t['unit']}"
        lines.append(_row(t["name"], val, lim, "met" if t["met"] else "MISSED"))
    lines += ["", f"Whole benchmark: {res['bench_seconds']:.0f} s"]
    return "\n".join(lines)


def main():
    start = time.perf_counter()
    res = {"schema": 1, "generated_utc": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()),
           "machine": machine(),
           "settings": {"repeats": REPEATS, "min_repeat_s": MIN_REPEAT_S,
                        "timer": "time.process_time (CPU time of this single-threaded process) per "
                                 "run, median of repeats, gc off; wall time (time.perf_counter) "
                                 "recorded alongside (wall_*); compile times are wall times",
                        "tolerance": TOL}}
    c3 = case(CASE)
    c3_exact = float(rp.mass_loss_exact(VELOCITY, c3.projectile, c3.target))
    print("first calls ...", flush=True)
    res["compile"] = {"first_call_s": bench_first_calls(c3)}
    for scheme in ("paper", "godunov"):        # warm up every kernel variant used below
        sim(c3, VELOCITY, scheme, abrasion=False)
        sim(c3, VELOCITY, scheme, dt=1e-5, nodes=16)
    sim(c3, VELOCITY, "godunov", integrator="euler")
    print("fresh interpreter with an empty numba cache ...", flush=True)
    res["compile"]["cold"] = cold_compile()
    print("single run: package against the baseline ...", flush=True)
    res["single_run"] = bench_single(c3)
    print("sweeps ...", flush=True)
    res["sweep"] = bench_sweep()
    print("work-precision ...", flush=True)
    res["work_precision"] = bench_work_precision(c3, c3_exact)
    print("spatial convergence ...", flush=True)
    res["spatial"] = bench_space(c3, c3_exact)
    print("convergence check ...", flush=True)
    res["convergence_check"] = bench_convergence_check()
    print("scaling ...", flush=True)
    res["scaling"] = bench_scaling(c3, res["work_precision"])
    res["targets"] = targets(res["single_run"], res["sweep"], res["convergence_check"])
    res["machine"]["load_average_end"] = list(os.getloadavg())
    res["bench_seconds"] = time.perf_counter() - start
    OUT.write_text(json.dumps(res, indent=1) + "\n")
    print()
    print(table(res))
    print(f"\nwrote {OUT.relative_to(HERE.parent)}")


if __name__ == "__main__":
    main()
