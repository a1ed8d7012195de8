"""``make bench``: time what the performance appendix reports, write ``benchmarks/results.json``.

Case 3 at 1000 m/s with abrasion unless said otherwise, every scheme at its defaults, through the
public API. Run times are medians of repeats of CPU seconds (``timeit`` on ``time.process_time``),
what is compared timed in turn and reported as a ratio; cold starts are wall times.
"""

from __future__ import annotations

import functools
import hashlib
import json
import math
import os
import platform
import subprocess
import sys
import tempfile
import time
import timeit
from importlib import metadata
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path[:0] = [str(ROOT / "benchmarks"), str(ROOT / "book")]
import baseline  # benchmarks/ and book/ are not packages: found on sys.path
from analysis.figures.depth import FIG5_VELOCITIES
from analysis.figures.mass_loss import FIG4_VELOCITIES

import replicate as rp
from replicate.convergence import extrapolate
from replicate.schemes import SCHEMES

OUT = ROOT / "benchmarks" / "results.json"
REPEATS, SERIES_REPEATS, SERIES_REPEAT_S, COLD_REPEATS = 5, 3, 0.05, 3
CASE, VELOCITY, NODES = 3, 1000.0, 128  # the single run and the work-precision series (m/s)
RATIO = 2.0  # refinement ratio of every series
DTS = {  # s, coarsest first, around each scheme's default step
    "paper": [8e-6 / RATIO**k for k in range(8)],
    "godunov": [1.6e-4 / RATIO**k for k in range(13)],
}
SPACE_NODES, SPACE_DT = [16, 32, 64, 128, 256, 512], 2.5e-7  # s
CHECK_VELOCITIES = [200.0, 1000.0, 1500.0]  # m/s
SCALE_NODES, SCALE_DT = [16, 32, 64, 128, 256, 512, 1024], 1e-6  # s (the baseline: up to 256)
case = functools.cache(rp.case)  # the paper's cases, loaded once (outside every timing)


def kernel_modules() -> list[str]:
    """The baseline's, ``simulate``'s, ``sweep``'s, the schemes' modules and what they use."""
    todo = [rp.simulate.__module__, rp.sweep.__module__, *(s.__module__ for s in SCHEMES.values())]
    todo.append(baseline.__name__)
    seen = set()
    while todo:
        name = todo.pop()
        if name not in seen:
            seen.add(name)
            for value in vars(sys.modules[name]).values():
                used = getattr(value, "__name__" if type(value) is type(sys) else "__module__", "")
                if isinstance(used, str) and used.partition(".")[0] == "replicate":
                    todo.append(used)
    return sorted(seen)


def kernel_sha256() -> str:
    """SHA-256 of the :func:`kernel_modules`' names and sources (not their paths)."""
    digest = hashlib.sha256()
    for name in kernel_modules():
        digest.update(name.encode() + b"\0" + Path(sys.modules[name].__file__).read_bytes() + b"\0")
    return digest.hexdigest()


def git(*args) -> list[str]:
    done = subprocess.run(["git", *args], cwd=ROOT, capture_output=True, text=True, check=True)
    return done.stdout.splitlines()


def measure(calls: dict, repeats=REPEATS, number=None, clock=time.process_time) -> dict:
    """Seconds per call of each of ``calls``, timed in turn within every repeat."""
    timers = {k: timeit.Timer(f, timer=clock) for k, f in calls.items()}
    loops = {k: number or t.autorange()[0] for k, t in timers.items()}
    samples = {k: [] for k in calls}
    for _ in range(repeats):
        for k, t in timers.items():
            samples[k].append(t.timeit(loops[k]) / loops[k])
    return {k: {"s": float(np.median(s)), "samples_s": s} for k, s in samples.items()}


def timed(scheme, dt, nodes) -> tuple:
    """The run and its median CPU s in repeats of >= :data:`SERIES_REPEAT_S` (< ``autorange``'s)."""
    call = functools.partial(run, CASE, VELOCITY, scheme, dt=dt, nodes=nodes)
    start = time.process_time()
    res = call()
    number = math.ceil(SERIES_REPEAT_S / max(time.process_time() - start, 1e-6))
    return res, measure({"run": call}, SERIES_REPEATS, number)["run"]["s"]


def run(n, v, scheme="godunov", abrasion=True, fn=rp.simulate, **numerics):
    """``fn`` (``simulate`` or ``sweep``) of paper case ``n`` at ``v`` m/s, or the baseline's."""
    c = case(n)
    if scheme == "baseline":
        return baseline.simulate(c.projectile, c.target, v, forcing=c.forcing, **numerics)
    num = rp.Numerics(**numerics) if numerics else None
    return fn(c, v, abrasion=abrasion, scheme=scheme, numerics=num)


FIELDS = {"steps": "steps", "depth_m": "depth", "mass_loss": "mass_loss"}  # key: Result attribute


def row(res, **extra) -> dict:
    return extra | {k: getattr(res, a) for k, a in FIELDS.items()} | {"valid": bool(res.valid)}


def add_errors(r: dict, ref: dict) -> dict:
    """``r`` with the relative errors of its ``depth_m`` and ``mass_loss`` against ``ref``."""
    return r.update({q + "_error": abs(r[q] / ref[q]["value"] - 1) for q in ref}) or r


def reference(rows: list[dict]) -> dict:
    """The book's extrapolation of ``rows`` (coarsest first); adds each row's errors."""
    ref = {}
    for q in ("depth_m", "mass_loss"):
        ex = extrapolate([r[q] for r in rows], RATIO)
        order = None if np.isnan(ex.order) else ex.order
        ref[q] = {"value": ex.value, "status": ex.status, "order": order}
    for r in rows:
        add_errors(r, ref)
    return ref


def slope(rows, x, y, start) -> float:
    """Least-squares exponent of ``y`` against ``x`` over the ``rows`` where ``x`` >= ``start``."""
    big = [r for r in rows if r[x] >= start]
    return float(np.polyfit(np.log([r[x] for r in big]), np.log([r[y] for r in big]), 1)[0])


COLD = """import json, sys, time
t0 = time.perf_counter()
import replicate as rp
c, t, cpu = rp.case(3), [time.perf_counter()], [time.process_time()]
for _ in range(2):
    rp.simulate(c.projectile, c.target, 1000.0, forcing=c.forcing, scheme=sys.argv[1])
    t.append(time.perf_counter())
    cpu.append(time.process_time())
print(json.dumps({"import_s": t[0] - t0, "first_call_s": t[1] - t[0], "second_call_s": t[2] - t[1],
                  "first_call_cpu_s": cpu[1] - cpu[0]}))
"""


def cold_start() -> dict:
    """Fresh processes with an empty, then a filled numba cache (the CPU time resists load)."""
    env = dict(os.environ, PYTHONPATH=str(Path(rp.__file__).parents[1]))
    runs = {s: {"empty_cache": [], "filled_cache": []} for s in SCHEMES}
    for _ in range(COLD_REPEATS):
        for scheme, out in runs.items():
            with tempfile.TemporaryDirectory() as cache:
                for key in out:
                    cmd, env["NUMBA_CACHE_DIR"] = [sys.executable, "-c", COLD, scheme], cache
                    done = subprocess.run(cmd, env=env, capture_output=True, text=True, check=True)
                    out[key].append(json.loads(done.stdout))
    return {
        s: {k: {q: float(np.median([r[q] for r in rs])) for q in rs[0]} for k, rs in o.items()}
        for s, o in runs.items()
    }


def single_run() -> dict:
    """Each scheme's run at its defaults and the baseline's at the paper scheme's dt and nodes."""
    dt, nodes = float(run(CASE, VELOCITY, "paper").t[1]), rp.Numerics().nodes  # Eq. (22)'s step
    calls = {
        "paper": lambda: run(CASE, VELOCITY, "paper"),
        "baseline": lambda: run(CASE, VELOCITY, "baseline", dt=dt, nodes=nodes),
        "godunov": lambda: run(CASE, VELOCITY),
    }
    timed, runs = measure(calls), {k: f() for k, f in calls.items()}
    out = {"paper_dt_s": dt, "nodes": nodes, "valid": {s: bool(runs[s].valid) for s in SCHEMES}}
    out |= {k: {s: getattr(r, a) for s, r in runs.items()} for k, a in FIELDS.items()}
    out["cpu_s"] = {k: t["s"] for k, t in timed.items()}
    out["samples_s"] = {k: t["samples_s"] for k, t in timed.items()}
    return out


def figure_sweeps() -> list[tuple]:
    """The ``rp.sweep`` calls of Figs. 4 and 5: (figure, case, scheme, abrasion, velocities m/s)."""
    kinds = [(f, s, True) for f in (4, 5) for s in SCHEMES] + [(5, "godunov", False)]
    v = {4: FIG4_VELOCITIES, 5: FIG5_VELOCITIES}
    return [(f, n, s, a, v[f]) for n in (3, 5) for f, s, a in kinds]


def sweeps() -> dict:
    calls = figure_sweeps()

    def every(scheme):
        return [run(n, v, s, a, rp.sweep) for _, n, s, a, v in calls if s == scheme]

    timed = measure({s: lambda s=s: every(s) for s in SCHEMES}, number=1)
    out = {"cpu_s": {s: t["s"] for s, t in timed.items()}}
    out["runs"] = {s: sum(len(c[-1]) for c in calls if c[2] == s) for s in SCHEMES}
    out["invalid_runs"] = {s: int(sum((~r["valid"]).sum() for r in every(s))) for s in SCHEMES}
    out["runs_per_figure"] = {f: sum(len(c[-1]) for c in calls if c[0] == f) for f in (4, 5)}
    return out


def work_precision(single: dict) -> dict:
    """Each scheme's :data:`DTS` series and default run against its extrapolation in dt."""
    out = {}
    for s, dts in DTS.items():
        rows = [row(res, dt_s=dt, cpu_s=cpu) for dt in dts for res, cpu in [timed(s, dt, NODES)]]
        ref = reference(rows)
        default = {k: single[k][s] for k in ("steps", "depth_m", "mass_loss", "valid", "cpu_s")}
        out[s] = {"rows": rows, "reference": ref, "default": add_errors(default, ref)}
        out[s]["steps_exponent"] = slope(rows, "steps", "cpu_s", 500)
    return out


def spatial() -> list[dict]:
    """The default run against its extrapolation in nodes, the rigid one against the exact depth."""
    points = []
    for n in (3, 5):
        c = case(n)
        for v in CHECK_VELOCITIES:
            rows = [row(run(n, v, dt=SPACE_DT, nodes=k), nodes=k) for k in SPACE_NODES]
            ref = reference(rows)
            point = row(run(n, v), case=n, velocity_m_s=v, rows=rows, reference=ref)
            point["mass_loss_exact"] = float(rp.mass_loss_exact(v, c.projectile, c.target))
            points.append(add_errors(point, ref))
        rigid = row(run(n, 1500.0, abrasion=False), case=n, velocity_m_s=1500.0, rigid=True)
        exact = rp.rigid_depth(c.projectile, c.forcing, 1500.0)
        rigid |= {"depth_m_error": abs(rigid["depth_m"] / exact - 1)}
        points.append(rigid | {"mass_loss_error": abs(rigid["mass_loss"])})
    return points


def scaling() -> dict:
    """CPU time per step against the node count at :data:`SCALE_DT`, exponent over >= 64 nodes."""
    out = {}
    for impl in (*SCHEMES, "baseline"):
        rows = []
        for n in SCALE_NODES[:5] if impl == "baseline" else SCALE_NODES:
            res, cpu = timed(impl, SCALE_DT, n)
            rows.append({"nodes": n, "steps": res.steps, "cpu_s": cpu})
            rows[-1]["cpu_s_per_step"] = cpu / res.steps
        out[impl] = {"rows": rows, "nodes_exponent": slope(rows, "nodes", "cpu_s_per_step", 64)}
    return out


def main() -> int:
    start, files = time.perf_counter(), [sys.modules[n].__file__ for n in kernel_modules()]
    # what was timed: the commit, the kernel modules, their hash, those that differ from the commit
    record = {"commit": git("rev-parse", "HEAD")[0], "kernel_modules": kernel_modules()}
    record["kernel_sha256"] = kernel_sha256()
    record["kernels_uncommitted"] = [ln[3:] for ln in git("status", "--porcelain", "--", *files)]
    cpu = [ln for ln in Path("/proc/cpuinfo").read_text().splitlines() if "model name" in ln]
    machine = {"cpu_model": cpu[0].split(":", 1)[1].strip() if cpu else "unknown"}
    machine |= {"cores": os.cpu_count(), "python": platform.python_version()}
    machine["versions"] = {p: metadata.version(p) for p in ("numpy", "numba", "llvmlite")}
    machine["load_average_start"] = os.getloadavg()[0]
    now = time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime())
    res = {"generated_utc": now, "provenance": record, "machine": machine, "case": CASE}
    res["velocity_m_s"] = VELOCITY
    res["repeats"] = {"runs": REPEATS, "series": SERIES_REPEATS, "cold_start": COLD_REPEATS}
    for step in (cold_start, single_run, sweeps, spatial, scaling, work_precision):
        began = time.perf_counter()
        res[step.__name__] = step(res["single_run"]) if step is work_precision else step()
        print(f"{step.__name__}: {time.perf_counter() - began:.0f} s", flush=True)
    res["machine"]["load_average_end"] = os.getloadavg()[0]
    res["bench_s"] = time.perf_counter() - start
    OUT.write_text(json.dumps(res, indent=1, allow_nan=False) + "\n")
    print(f"wrote {OUT.relative_to(ROOT)} in {res['bench_s']:.0f} s")
    cpu = res["single_run"]["cpu_s"]
    for s in SCHEMES:
        cold, ratio = res["cold_start"][s]["empty_cache"]["first_call_s"], cpu["baseline"] / cpu[s]
        print(f"{s}: cold start {cold:.2g} s, one run {cpu[s]:.2g} s, baseline/{s} {ratio:.0f}x")
    if kernel_sha256() != record["kernel_sha256"]:
        print("error: the kernel sources changed during the run: run make bench again")
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
