"""The benchmark (benchmarks/bench.py), the record of what it timed, and the appendix's tables.

``test_results_describe_the_timed_code`` fails whenever the code the benchmark times changed
after ``make bench`` last wrote ``benchmarks/results.json``: the remedy is ``make bench``.
"""

import importlib
import json
import math
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
import pytest
from analysis.figures import performance as perf

from replicate.convergence import extrapolate

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "benchmarks"))
import bench

RESULTS = json.loads(bench.OUT.read_text())


def test_results_describe_the_timed_code():
    recorded, now = RESULTS["provenance"], bench.kernel_sha256()
    changed = sorted(set(recorded["kernel_modules"]) ^ set(bench.kernel_modules()))
    assert now == recorded["kernel_sha256"], (
        f"benchmarks/results.json was measured on other code than the tree holds (sha256 "
        f"{recorded['kernel_sha256'][:12]} recorded at commit {recorded['commit'][:12]}, "
        f"{now[:12]} now; modules added or removed: {changed or 'none'}): "
        "run make bench, then re-execute book/appendix_performance.ipynb"
    )


def test_record_follows_the_timed_modules_only(tmp_path, monkeypatch):
    modules = bench.kernel_modules()
    scheme_modules = {cls.__module__ for cls in bench.SCHEMES.values()}
    assert scheme_modules | {"replicate.procedure", "replicate.abrasion"} <= set(modules)
    assert "replicate.cli" not in modules  # nothing the kernels use
    before = bench.kernel_sha256()
    # a file that the kernels do not use changes, a kernel's file moves, a kernel's file changes
    cases = [("replicate.cli", 1, False), ("replicate.abrasion", 0, False)]
    for name, change, counts in [*cases, ("replicate.abrasion", 1, True)]:
        module = importlib.import_module(name)
        moved = tmp_path / f"{name}{change}.py"
        moved.write_bytes(Path(module.__file__).read_bytes() + b"# changed\n" * change)
        with monkeypatch.context() as patch:
            patch.setattr(module, "__file__", str(moved))
            assert (bench.kernel_sha256() != before) == counts, (name, change)


def test_measure_times_in_turn_and_takes_medians():
    now = [0.0]

    def call(step_s):
        return lambda: now.__setitem__(0, now[0] + step_s)

    timed = bench.measure({"slow": call(0.5), "fast": call(1 / 64)}, 3, clock=lambda: now[0])
    # autorange tries 1, 2, 5, 10, 20 calls until a repeat lasts >= 0.2 s
    assert timed["fast"]["samples_s"] == [1 / 64] * 3 and timed["fast"]["s"] == 1 / 64
    assert timed["slow"]["s"] / timed["fast"]["s"] == pytest.approx(32.0, rel=1e-12)


def test_reference_is_the_books_extrapolation():
    h = 0.1 / 2.0 ** np.arange(4)
    rows = [{"depth_m": 0.7 + 0.2 * x**1.5, "mass_loss": 0.1 + x} for x in h]
    ref = bench.reference(rows)
    ex = extrapolate([r["depth_m"] for r in rows], bench.RATIO)
    assert ref["depth_m"] == {"value": ex.value, "status": "asymptotic", "order": ex.order}
    assert ref["depth_m"]["value"] == pytest.approx(0.7, rel=1e-12)
    assert rows[0]["depth_m_error"] == pytest.approx(0.2 * 0.1**1.5 / 0.7, rel=1e-9)


def test_sweeps_count_the_figures_runs():
    calls = bench.figure_sweeps()
    v4, v5 = (len(next(c[-1] for c in calls if c[0] == f)) for f in (4, 5))
    # Fig. 4: both schemes with abrasion; Fig. 5: rigid and both schemes with abrasion; 2 cases
    assert RESULTS["sweeps"]["runs"] == {"godunov": 2 * (v4 + 2 * v5), "paper": 2 * (v4 + v5)}
    assert 0 <= RESULTS["sweeps"]["invalid_runs"]["paper"] <= RESULTS["sweeps"]["runs"]["paper"]


def test_tables_and_figures_show_the_results():
    s = RESULTS["single_run"]
    assert s["steps"]["baseline"] == s["steps"]["paper"]  # the same numerics
    speedup = s["cpu_s"]["baseline"] / s["cpu_s"]["paper"]
    verdicts = perf.targets(RESULTS)
    assert verdicts["verdict"].iloc[2] == ("met" if speedup >= perf.TARGET_SPEEDUP else "missed")
    shown = perf.speed_table(RESULTS).set_index("what")["speed-up"]
    assert float(
        shown[f"{perf._NAME['paper']} (scheme='paper')"].replace(",", "")
    ) == pytest.approx(speedup, 5e-3)
    assert len(perf.order_table(RESULTS)) == len(RESULTS["work_precision"]) + 1
    assert len(perf.scaling_table(RESULTS)) == len(RESULTS["scaling"])
    fig, data = perf.fig_work_precision(RESULTS)
    plt.close(fig)
    for scheme, m in RESULTS["work_precision"].items():
        d = data[(data["scheme"] == scheme) & ~data["default"]]
        err = np.abs(d["depth_m"] / m["reference"]["depth_m"]["value"] - 1)
        drawn = d["depth_m_error"].notna()
        assert drawn.any() and np.allclose(d["depth_m_error"][drawn], err[drawn], rtol=1e-12)
    fig, data = perf.fig_spatial(RESULTS)
    plt.close(fig)
    assert list(data["nodes"]) == bench.SPACE_NODES


def test_invalid_runs_are_not_drawn_and_errors_miss_the_target():
    res = json.loads(json.dumps(RESULTS))
    res["work_precision"]["paper"]["rows"][0]["valid"] = False
    fig, data = perf.fig_work_precision(res)
    plt.close(fig)
    first = data[data["scheme"] == "paper"].iloc[0]
    assert not first["valid"] and math.isnan(first["depth_m_error"])
    res["spatial"][0]["mass_loss_error"] = 2 * perf.TOL
    assert perf.targets(res)["verdict"].iloc[0] == "missed"
