"""Benchmark harness: what ``make bench`` measures (``benchmarks/run.py`` writes and reports it).

Every run time is the CPU time of this single-threaded process (``time.process_time``), measured
with :mod:`timeit` (``Timer.autorange`` picks the number of calls per repeat so that a repeat
lasts at least 0.2 s; the garbage collector is off while timing), as the median of repeats.
CPU time leaves out the time the process waits for a core while other jobs run, so it is the cost
of the code itself. Where the package is compared with the plain-Python baseline
(``benchmarks/baseline.py``) both are timed in this process, repeat by repeat in turn, and the
comparison is a ratio. Compile times and the parallel calibration grid are wall-clock times
(``time.perf_counter``): CPU time would leave out the compiler's child process and the workers.

Sections (the paper's case 3 at 1000 m/s with abrasion unless said otherwise):

1. compile: the first call of each scheme in this process (numba cache as found on disk), and a
   fresh interpreter with an empty numba cache (the true compile time).
2. single run: ``scheme="paper"`` at the default numerics against the baseline at identical
   numerics, and the default scheme at its own defaults.
3. figure sweeps: the ``rp.sweep`` calls behind the book's Figs. 4 and 5, per scheme.
4. work-precision: error in depth and mass loss against CPU time per run over a range of dt at
   128 nodes (the paper scheme; the default scheme with Euler and with midpoint steps), against
   the Richardson-extrapolated reference in dt of each (:func:`replicate.convergence.extrapolate`,
   the extrapolation the book's convergence study uses); spatial convergence of the default
   scheme over 16..512 nodes against a reference extrapolated in the node count.
5. convergence check: the default scheme at its defaults at six points against references
   extrapolated in the node count (:func:`replicate.convergence.refinement_runs`), two rigid runs
   against the exact rigid-body depth.
6. scaling: cost per step against the node count, cost per run against the number of steps.
7. calibration grid: ``analysis.studies.calibration.likelihood_grid`` serial against two workers.
8. targets: converged run <= 50 ms, the Figs. 4-5 sweeps of the default scheme <= 3 s, the paper
   scheme >= 100x faster than the baseline at identical numerics.
"""

from __future__ import annotations

import json
import math
import os
import platform
import subprocess
import sys
import tempfile
import time
import timeit
from collections.abc import Callable
from concurrent.futures import ProcessPoolExecutor
from importlib import metadata
from pathlib import Path

import numpy as np
from analysis.figures.depth import FIG5_VELOCITIES
from analysis.figures.mass_loss import FIG4_VELOCITIES
from analysis.studies import calibration

import replicate as rp
from replicate import convergence
from replicate.cases import case
from replicate.procedure import DEFAULT_DT

sys.path.insert(0, str(Path(__file__).resolve().parent))
import baseline  # benchmarks/ is not a package: imported from sys.path

REPEATS = 5  # repeats of every timing (median)
SERIES_REPEATS = 3  # repeats of each level of the work-precision and scaling series
CASE, VELOCITY = 3, 1000.0  # the single-run benchmark: m/s
RATIO = 2.0  # refinement ratio of every series (dt halved, nodes doubled)
WP_NODES = 128
DT_PAPER = [DEFAULT_DT["paper"] * RATIO**k for k in range(5, -3, -1)]  # 8e-6 .. 6.25e-8 s
DT_GODUNOV = [DEFAULT_DT["godunov"] * RATIO**k for k in range(4, -9, -1)]  # 1.6e-4 .. 3.9e-8 s
SPACE_NODES = [16, 32, 64, 128, 256, 512]
SPACE_DT = 2.5e-7  # s
SCALE_NODES = [16, 32, 64, 128, 256, 512, 1024]
SCALE_NODES_BASELINE = [16, 32, 64, 128, 256]
SCALE_DT = 1e-6  # s
CHECK_VELOCITIES = (200.0, 1000.0, 1500.0)  # m/s, for cases 3 and 5
TOL = 1e-3  # "converged": 0.1 % in depth and mass loss
TARGET_RUN_S, TARGET_SWEEP_S, TARGET_RATIO = 0.050, 3.0, 100.0
GRID_WORKERS = 2
GRID_SERIES = "case 3"  # the calibration grid benchmark: this series, the chapter's kappas and
GRID_A_STRIDE = 2  # every 2nd of its A factors (half its grid, to keep make bench short)


# ---------------------------------------------------------------- timing


def measure_alternating(
    calls: dict[str, Callable[[], object]],
    repeats: int = REPEATS,
    number: int | None = None,
    clock: Callable[[], float] = time.process_time,
) -> dict[str, dict]:
    """Seconds per call of each of ``calls``, timed in turn within every repeat.

    Each call gets a :class:`timeit.Timer` on ``clock``; ``number`` calls per repeat (if None,
    what ``Timer.autorange`` chooses for that call). Timing the calls in turn, repeat by repeat,
    exposes them to the same machine state, so their ratio is fair.

    Returns
    -------
    dict
        Per call: ``s`` (median seconds per call), ``samples_s`` (seconds per call of each
        repeat) and ``loops`` (calls per repeat).
    """
    if repeats < 1:
        raise ValueError(f"repeats must be a positive integer, got {repeats!r}")
    timers = {name: timeit.Timer(fn, timer=clock) for name, fn in calls.items()}
    loops = {name: t.autorange()[0] if number is None else number for name, t in timers.items()}
    samples: dict[str, list[float]] = {name: [] for name in calls}
    for _ in range(repeats):
        for name, t in timers.items():
            samples[name].append(t.timeit(loops[name]) / loops[name])
    return {
        name: {"s": float(np.median(s)), "samples_s": s, "loops": loops[name]}
        for name, s in samples.items()
    }


def measure(fn: Callable[[], object], repeats: int = REPEATS, number: int | None = None) -> dict:
    """CPU seconds per call of ``fn``: :func:`measure_alternating` of that one call."""
    return measure_alternating({"run": fn}, repeats, number)["run"]


def ratio(numerator: dict, denominator: dict) -> dict:
    """Ratio of two :func:`measure_alternating` results: of the medians, and the median of the
    per-repeat ratios (the repeats were taken in turn, so pairing them is meaningful)."""
    pairs = [a / b for a, b in zip(numerator["samples_s"], denominator["samples_s"])]
    return {
        "of_medians": numerator["s"] / denominator["s"],
        "median_of_pairs": float(np.median(pairs)),
    }


# ---------------------------------------------------------------- numerics


def rel_err(x: float, ref: float) -> float:
    return abs(x - ref) / abs(ref)


def fit_exponent(x, y) -> float:
    """Least-squares slope of log y against log x."""
    return float(np.polyfit(np.log(x), np.log(y), 1)[0])


def _json_float(x: float) -> float | None:
    return None if math.isnan(x) else float(x)


def reference(values) -> dict:
    """The reference of a refinement sequence (coarsest first, refined by :data:`RATIO`):
    :func:`replicate.convergence.extrapolate`, with an undefined order as None (JSON)."""
    ex = convergence.extrapolate(values, RATIO)
    return {"value": ex.value, "observed_order": _json_float(ex.order), "status": ex.status}


def _with_errors(rows: list[dict], extra: dict | None = None) -> dict:
    """Reference of ``depth_m`` and ``mass_loss`` over ``rows``; adds each row's errors."""
    ref = {q: reference([r[q] for r in rows]) for q in ("depth_m", "mass_loss")}
    for r in rows:
        r["depth_error"] = rel_err(r["depth_m"], ref["depth_m"]["value"])
        r["mass_loss_error"] = rel_err(r["mass_loss"], ref["mass_loss"]["value"])
        for key, value in (extra or {}).items():
            r[key] = rel_err(r["mass_loss"], value)
    return ref


def _fitted_order(rows, x="dt_s", q="depth_error", last=6):
    """Order from the least-squares slope of log(error) against log(x) over the ``last`` finest
    levels with a non-zero error, the finest level (whose error the reference sets) left out;
    positive when the error falls as dt falls or as the node count grows."""
    pts = [(r[x], r[q]) for r in rows[-last - 1 : -1] if r[q] > 0]
    if len(pts) < 3:
        return None
    slope = fit_exponent([p[0] for p in pts], [p[1] for p in pts])
    return slope if x == "dt_s" else -slope


# ---------------------------------------------------------------- machine


def cpu_model() -> str:
    """The CPU's "model name" from /proc/cpuinfo ("unknown" where there is none)."""
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return "unknown"


def machine() -> dict:
    versions = {}
    for pkg in ("numpy", "numba", "pandas", "llvmlite", "replicate"):
        try:
            versions[pkg] = metadata.version(pkg)
        except metadata.PackageNotFoundError:
            versions[pkg] = None
    return {
        "cpu_model": cpu_model(),
        "cores": os.cpu_count(),
        "cores_available": len(os.sched_getaffinity(0)),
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


def cold_compile() -> dict:
    """First calls in a fresh interpreter whose numba cache directory is empty (wall time)."""
    with tempfile.TemporaryDirectory() as cache:
        env = dict(os.environ, NUMBA_CACHE_DIR=cache)
        done = subprocess.run(
            [sys.executable, "-c", COLD_SCRIPT], env=env, capture_output=True, text=True, check=True
        )
    return json.loads(done.stdout.strip().splitlines()[-1])


# ---------------------------------------------------------------- benchmarks


def sim(c, v, scheme, abrasion=True, **numerics):
    return rp.simulate(
        c.projectile,
        c.target,
        v,
        forcing=c.forcing,
        abrasion=abrasion,
        scheme=scheme,
        numerics=rp.Numerics(**numerics),
    )


def bench_first_calls(c3) -> dict:
    """Wall time of the first call of each scheme in this process (compile or cache load)."""
    out = {}
    for scheme in ("paper", "godunov"):
        start = time.perf_counter()
        sim(c3, VELOCITY, scheme)
        out[scheme] = time.perf_counter() - start
    return out


def bench_single(c3) -> dict:
    defaults = rp.Numerics()
    dt_paper = DEFAULT_DT["paper"]
    calls = {
        "paper": lambda: sim(c3, VELOCITY, "paper"),
        "baseline": lambda: baseline.simulate(
            c3.projectile,
            c3.target,
            VELOCITY,
            forcing=c3.forcing,
            abrasion=True,
            dt=dt_paper,
            nodes=defaults.nodes,
            t_max=defaults.t_max,
            max_steps=defaults.max_steps,
        ),
        "godunov": lambda: sim(c3, VELOCITY, "godunov"),
    }
    timed = measure_alternating(calls)
    runs = {name: fn() for name, fn in calls.items()}
    paper_vs_base = ratio(timed["baseline"], timed["paper"])
    return {
        "case": CASE,
        "velocity_m_s": VELOCITY,
        "abrasion": True,
        "paper_numerics": {"dt_s": dt_paper, "nodes": defaults.nodes},
        "godunov_numerics": {
            "dt_s": DEFAULT_DT["godunov"],
            "nodes": defaults.nodes,
            "integrator": defaults.integrator,
            "cfl": defaults.cfl,
        },
        "package_paper_s": timed["paper"]["s"],
        "baseline_s": timed["baseline"]["s"],
        "godunov_s": timed["godunov"]["s"],
        "ratio_baseline_to_paper": paper_vs_base["of_medians"],
        "ratio_median_of_pairs": paper_vs_base["median_of_pairs"],
        "ratio_baseline_to_godunov": ratio(timed["baseline"], timed["godunov"])["of_medians"],
        "samples_s": {name: t["samples_s"] for name, t in timed.items()},
        "loops": {name: t["loops"] for name, t in timed.items()},
        "steps": {name: r.steps for name, r in runs.items()},
        "depth_m": {name: r.depth for name, r in runs.items()},
        "mass_loss": {name: r.mass_loss for name, r in runs.items()},
        "valid": {name: bool(runs[name].valid) for name in ("paper", "godunov")},
        "agreement_rel": {
            "depth": rel_err(runs["baseline"].depth, runs["paper"].depth),
            "mass_loss": rel_err(runs["baseline"].mass_loss, runs["paper"].mass_loss),
        },
    }


def figure_sweeps() -> list[dict]:
    """The ``rp.sweep`` calls the book's Figs. 4 and 5 make for cases 3 and 5.

    Fig. 4 (:func:`analysis.figures.mass_loss.fig4`): the mass loss with abrasion under both
    schemes at :data:`~analysis.figures.mass_loss.FIG4_VELOCITIES`; Fig. 5
    (:func:`analysis.figures.depth.fig5`): the depth of the rigid projectile (default
    scheme) and of the abrading one under both schemes at
    :data:`~analysis.figures.depth.FIG5_VELOCITIES`; every sweep at its default numerics.
    """
    calls = []
    for n in (3, 5):
        for scheme in ("godunov", "paper"):
            calls.append(
                {"figure": 4, "case": n, "scheme": scheme, "abrasion": True, "v": FIG4_VELOCITIES}
            )
        calls.append(
            {"figure": 5, "case": n, "scheme": "godunov", "abrasion": False, "v": FIG5_VELOCITIES}
        )
        for scheme in ("godunov", "paper"):
            calls.append(
                {"figure": 5, "case": n, "scheme": scheme, "abrasion": True, "v": FIG5_VELOCITIES}
            )
    return calls


def bench_sweep() -> dict:
    calls = figure_sweeps()
    cases = {n: case(n) for n in {c["case"] for c in calls}}

    def one(call):
        c = cases[call["case"]]
        return rp.sweep(
            c.projectile,
            c.target,
            call["v"],
            forcing=c.forcing,
            abrasion=call["abrasion"],
            scheme=call["scheme"],
        )

    def run(scheme):
        def go():
            for call in calls:
                if call["scheme"] == scheme:
                    one(call)

        return go

    timed = measure_alternating({s: run(s) for s in ("godunov", "paper")}, number=1)
    # the figures draw what the runs give, valid or not (they mark the invalid ones): count them
    invalid = [int((~one(call)["valid"]).sum()) for call in calls]
    return {
        "calls": [
            {
                "figure": c["figure"],
                "case": c["case"],
                "scheme": c["scheme"],
                "abrasion": c["abrasion"],
                "velocities_m_s": [float(c["v"][0]), float(c["v"][-1]), len(c["v"])],
                "invalid_runs": n_invalid,
            }
            for c, n_invalid in zip(calls, invalid)
        ],
        **{
            key: {
                s: sum(n for c, n in zip(calls, count) if c["scheme"] == s)
                for s in ("godunov", "paper")
            }
            for key, count in (("runs", [len(c["v"]) for c in calls]), ("invalid_runs", invalid))
        },
        "runs_per_figure": {
            str(f): sum(len(c["v"]) for c in calls if c["figure"] == f) for f in (4, 5)
        },
        **{f"{s}_s": t["s"] for s, t in timed.items()},
        **{f"{s}_samples_s": t["samples_s"] for s, t in timed.items()},
    }


def _series(c3, scheme, dts, integrator) -> list[dict]:
    rows = []
    for dt in dts:
        kw = {"dt": dt, "nodes": WP_NODES}
        if scheme == "godunov":
            kw["integrator"] = integrator
        res = sim(c3, VELOCITY, scheme, **kw)
        m = measure(lambda kw=kw: sim(c3, VELOCITY, scheme, **kw), repeats=SERIES_REPEATS)
        rows.append(
            {
                "dt_s": dt,
                "steps": res.steps,
                "seconds": m["s"],
                "depth_m": res.depth,
                "mass_loss": res.mass_loss,
                "reason": res.reason,
                "valid": bool(res.valid),
            }
        )
    return rows


def _cheapest(rows):
    ok = [r for r in rows if r["valid"] and r["depth_error"] <= TOL and r["mass_loss_error"] <= TOL]
    if not ok:
        return None
    best = min(ok, key=lambda r: r["seconds"])
    return {k: best[k] for k in ("dt_s", "seconds", "steps", "depth_error", "mass_loss_error")}


def bench_work_precision(c3, c3_exact_ml) -> dict:
    methods = {
        "paper": ("paper scheme (Euler-type)", "paper", DT_PAPER, "midpoint"),
        "godunov_euler": ("godunov, Euler", "godunov", DT_GODUNOV, "euler"),
        "godunov_midpoint": ("godunov, midpoint (default)", "godunov", DT_GODUNOV, "midpoint"),
    }
    out = {"case": CASE, "velocity_m_s": VELOCITY, "nodes": WP_NODES, "methods": {}}
    for key, (label, scheme, dts, integrator) in methods.items():
        rows = _series(c3, scheme, dts, integrator)
        ref = _with_errors(rows)
        out["methods"][key] = {
            "label": label,
            "scheme": scheme,
            "integrator": integrator if scheme == "godunov" else None,
            "default_dt_s": DEFAULT_DT[scheme],
            "rows": rows,
            "reference": ref,
            "fitted_order": {
                "depth": _fitted_order(rows),
                "mass_loss": _fitted_order(rows, q="mass_loss_error"),
            },
            "cheapest_within_tol": _cheapest(rows),
        }
    out["mass_loss_exact"] = c3_exact_ml
    return out


def bench_space(c3, c3_exact_ml) -> dict:
    rows = []
    for n in SPACE_NODES:
        kw = {"dt": SPACE_DT, "nodes": n}
        res = sim(c3, VELOCITY, "godunov", **kw)
        m = measure(lambda kw=kw: sim(c3, VELOCITY, "godunov", **kw), repeats=SERIES_REPEATS)
        rows.append(
            {
                "nodes": n,
                "steps": res.steps,
                "seconds": m["s"],
                "depth_m": res.depth,
                "mass_loss": res.mass_loss,
                "valid": bool(res.valid),
            }
        )
    ref = _with_errors(rows, extra={"mass_loss_error_vs_exact": c3_exact_ml})
    return {
        "case": CASE,
        "velocity_m_s": VELOCITY,
        "scheme": "godunov",
        "integrator": "midpoint",
        "dt_s": SPACE_DT,
        "rows": rows,
        "reference": ref,
        "fitted_order": {"depth": _fitted_order(rows, x="nodes", last=len(rows) - 1)},
        "mass_loss_exact": c3_exact_ml,
    }


def bench_convergence_check() -> dict:
    """Default-numerics runs of the default scheme against references extrapolated in the node
    count (:func:`replicate.convergence.refinement_runs` and ``summarize``, the book's study)."""
    base = rp.Numerics(dt=SPACE_DT, nodes=SPACE_NODES[-3])
    points = []
    for n in (3, 5):
        c = case(n)
        runs = convergence.refinement_runs(
            n, CHECK_VELOCITIES, parameter="nodes", levels=3, base=base, ratio=RATIO
        )
        summary = convergence.summarize(runs, RATIO).set_index(
            ["striking_velocity_m_s", "quantity"]
        )
        for v in CHECK_VELOCITIES:
            res = sim(c, v, "godunov")
            ref = {
                q: float(summary.loc[(v, q), "reference_value"]) for q in ("depth_m", "mass_loss")
            }
            points.append(
                {
                    "case": n,
                    "velocity_m_s": v,
                    "abrasion": True,
                    "depth_m": res.depth,
                    "mass_loss": res.mass_loss,
                    "valid": bool(res.valid),
                    "depth_ref_m": ref["depth_m"],
                    "mass_loss_ref": ref["mass_loss"],
                    "reference_status": {
                        q: str(summary.loc[(v, q), "status"]) for q in ("depth_m", "mass_loss")
                    },
                    "depth_error": rel_err(res.depth, ref["depth_m"]),
                    "mass_loss_error": rel_err(res.mass_loss, ref["mass_loss"]),
                }
            )
    for n in (3, 5):  # rigid runs against the exact rigid-body depth
        c = case(n)
        res = sim(c, 1500.0, "godunov", abrasion=False)
        exact = rp.rigid_depth(c.projectile, c.forcing, 1500.0)
        points.append(
            {
                "case": n,
                "velocity_m_s": 1500.0,
                "abrasion": False,
                "depth_m": res.depth,
                "mass_loss": res.mass_loss,
                "valid": bool(res.valid),
                "depth_ref_m": exact,
                "mass_loss_ref": 0.0,
                "reference_status": {"depth_m": "exact", "mass_loss": "exact"},
                "depth_error": rel_err(res.depth, exact),
                "mass_loss_error": abs(res.mass_loss),
            }
        )
    return {
        "points": points,
        "max_depth_error": max(p["depth_error"] for p in points),
        "max_mass_loss_error": max(p["mass_loss_error"] for p in points),
        "all_valid": all(p["valid"] for p in points),
        "reference": f"godunov extrapolated in nodes {SPACE_NODES[-3:]} at dt {SPACE_DT:g} s "
        "(replicate.convergence); rigid: rp.rigid_depth",
    }


def bench_scaling(c3, wp) -> dict:
    nodes = {}
    for scheme in ("godunov", "paper"):
        rows = []
        for n in SCALE_NODES:
            res = sim(c3, VELOCITY, scheme, dt=SCALE_DT, nodes=n)
            m = measure(
                lambda s=scheme, n=n: sim(c3, VELOCITY, s, dt=SCALE_DT, nodes=n),
                repeats=SERIES_REPEATS,
            )
            rows.append(
                {
                    "nodes": n,
                    "steps": res.steps,
                    "seconds": m["s"],
                    "seconds_per_step": m["s"] / res.steps,
                }
            )
        nodes[scheme] = rows
    rows = []
    for n in SCALE_NODES_BASELINE:

        def run(n=n):
            return baseline.simulate(
                c3.projectile, c3.target, VELOCITY, forcing=c3.forcing, dt=SCALE_DT, nodes=n
            )

        res = run()
        m = measure(run, repeats=SERIES_REPEATS)
        rows.append(
            {
                "nodes": n,
                "steps": res.steps,
                "seconds": m["s"],
                "seconds_per_step": m["s"] / res.steps,
            }
        )
    nodes["baseline"] = rows

    def exponent(rs):
        return fit_exponent([r["nodes"] for r in rs], [r["seconds_per_step"] for r in rs])

    node_exp = {
        k: {"all": exponent(rs), "nodes_ge_64": exponent([r for r in rs if r["nodes"] >= 64])}
        for k, rs in nodes.items()
    }
    steps_exp = {}
    for key, meth in wp["methods"].items():
        rs = [r for r in meth["rows"] if r["steps"] >= 500]
        steps_exp[key] = fit_exponent([r["steps"] for r in rs], [r["seconds"] for r in rs])
    return {
        "nodes": {"dt_s": SCALE_DT, "rows": nodes, "exponent_seconds_per_step": node_exp},
        "steps": {
            "nodes": WP_NODES,
            "source": "work_precision rows with >= 500 steps",
            "exponent_seconds_per_run": steps_exp,
        },
    }


def bench_calibration_grid() -> dict:
    """The calibration grid of one series, one worker against :data:`GRID_WORKERS` (wall time).

    :func:`analysis.studies.calibration.likelihood_grid` for :data:`GRID_SERIES` at the
    calibration chapter's numerics, its ``KAPPAS`` and every :data:`GRID_A_STRIDE`-th of its
    ``A_FACTORS``: with ``workers=1`` (in this process); with ``workers=GRID_WORKERS`` (a pool
    started by the call, whose workers make their first kernel calls in it); and on a pool that
    has already run one grid (``executor=``, as ``calibrate`` shares one pool between series).
    Wall time, since CPU time would not count the workers; it therefore depends on what else the
    machine runs.
    """
    s = calibration.series(GRID_SERIES)
    A = calibration.A_FACTORS[::GRID_A_STRIDE] * s.forcing.A
    kappas = calibration.KAPPAS

    def grid(**how):
        return lambda: calibration.likelihood_grid(
            s, A, kappas, numerics=calibration.NUMERICS, **how
        )

    with ProcessPoolExecutor(GRID_WORKERS) as pool:
        serial, pooled = grid(workers=1)(), grid(executor=pool)()
        timed = measure_alternating(
            {
                "serial": grid(workers=1),
                "new_pool": grid(workers=GRID_WORKERS),
                "warm_pool": grid(executor=pool),
            },
            repeats=SERIES_REPEATS,
            number=1,
            clock=time.perf_counter,
        )
    return {
        "series": GRID_SERIES,
        "grid": [int(A.size), int(kappas.size)],
        "a_factor_stride": GRID_A_STRIDE,
        "shots": int(s.depths.size),
        "runs": int(A.size * kappas.size * s.depths.size),
        "workers": GRID_WORKERS,
        "repeats": SERIES_REPEATS,
        **{f"{k}_s": t["s"] for k, t in timed.items()},
        "samples_s": {k: t["samples_s"] for k, t in timed.items()},
        "ratio_serial_to_new_pool": ratio(timed["serial"], timed["new_pool"])["of_medians"],
        "ratio_serial_to_warm_pool": ratio(timed["serial"], timed["warm_pool"])["of_medians"],
        "same_loglik": bool(np.array_equal(serial.log_likelihood, pooled.log_likelihood)),
        "load_average": list(os.getloadavg()),
    }


def targets(single, sweep, check) -> list[dict]:
    run_s = single["godunov_s"]
    converged = (
        check["all_valid"]
        and check["max_depth_error"] <= TOL
        and check["max_mass_loss_error"] <= TOL
    )
    return [
        {
            "name": "converged_run",
            "description": "one converged run (0.1 % in depth and mass loss against the "
            "extrapolated reference) in at most 50 ms: default scheme at its defaults, "
            "case 3 at 1000 m/s",
            "value": run_s,
            "limit": TARGET_RUN_S,
            "unit": "s",
            "max_depth_error": check["max_depth_error"],
            "max_mass_loss_error": check["max_mass_loss_error"],
            "converged": converged,
            "met": bool(converged and run_s <= TARGET_RUN_S),
        },
        {
            "name": "sweep",
            "description": f"the {sweep['runs']['godunov']} default-scheme runs behind Figs. 4 "
            "and 5 (rp.sweep, default numerics) in at most 3 s",
            "value": sweep["godunov_s"],
            "limit": TARGET_SWEEP_S,
            "unit": "s",
            "met": bool(sweep["godunov_s"] <= TARGET_SWEEP_S),
        },
        {
            "name": "speedup",
            "description": "at least 100x faster than the plain-Python baseline at identical "
            "numerics (scheme='paper', default dt and nodes)",
            "value": single["ratio_baseline_to_paper"],
            "limit": TARGET_RATIO,
            "unit": "x",
            "met": bool(single["ratio_baseline_to_paper"] >= TARGET_RATIO),
        },
    ]


def run_all(log: Callable[[str], None] = print) -> dict:
    """Every benchmark, in order; returns the results (``benchmarks/run.py`` adds the provenance
    and writes them). ``log`` receives a line before each section."""
    start = time.perf_counter()
    res = {
        "schema": 2,
        "generated_utc": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()),
        "machine": machine(),
        "settings": {
            "repeats": REPEATS,
            "series_repeats": SERIES_REPEATS,
            "timer": "timeit.Timer(timer=time.process_time): CPU time of this single-threaded "
            "process per call, calls per repeat from Timer.autorange, median of repeats, gc off; "
            "compile times and the calibration grid: wall time (time.perf_counter)",
            "tolerance": TOL,
            "extrapolation": "replicate.convergence.extrapolate",
        },
    }
    c3 = case(CASE)
    c3_exact = float(rp.mass_loss_exact(VELOCITY, c3.projectile, c3.target))
    log("first calls ...")
    res["compile"] = {"first_call_s": bench_first_calls(c3)}
    for scheme in ("paper", "godunov"):  # warm up every kernel variant used below
        sim(c3, VELOCITY, scheme, abrasion=False)
        sim(c3, VELOCITY, scheme, dt=1e-5, nodes=16)
    sim(c3, VELOCITY, "godunov", integrator="euler")
    log("fresh interpreter with an empty numba cache ...")
    res["compile"]["cold"] = cold_compile()
    log("single run: package against the baseline ...")
    res["single_run"] = bench_single(c3)
    log("the sweeps behind Figs. 4 and 5 ...")
    res["sweep"] = bench_sweep()
    log("work-precision ...")
    res["work_precision"] = bench_work_precision(c3, c3_exact)
    log("spatial convergence ...")
    res["spatial"] = bench_space(c3, c3_exact)
    log("convergence check ...")
    res["convergence_check"] = bench_convergence_check()
    log("scaling ...")
    res["scaling"] = bench_scaling(c3, res["work_precision"])
    log("calibration grid ...")
    res["calibration_grid"] = bench_calibration_grid()
    res["targets"] = targets(res["single_run"], res["sweep"], res["convergence_check"])
    res["machine"]["load_average_end"] = list(os.getloadavg())
    res["bench_seconds"] = time.perf_counter() - start
    return res
