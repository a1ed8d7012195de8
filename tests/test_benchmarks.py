"""The benchmark harness (benchmarks/), the record of what it measured, and the appendix's tables.

``test_results_are_newer_than_the_kernels`` fails whenever a kernel source changed after
``make bench`` last wrote ``benchmarks/results.json``: the remedy is to run ``make bench``.
"""

import json
import math
import subprocess
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
import pytest
from analysis.figures import performance as fp

from replicate import convergence

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "benchmarks"))
import harness
import provenance
import report

RESULTS = json.loads((ROOT / "benchmarks" / "results.json").read_text())


def test_results_are_newer_than_the_kernels():
    recorded = RESULTS["provenance"]["kernel_sha256"]
    now = provenance.kernel_sha256()
    changed = sorted(
        set(provenance.provenance()["kernel_sources"])
        ^ set(RESULTS["provenance"]["kernel_sources"])
    )
    assert now == recorded, (
        "benchmarks/results.json was measured on other kernel sources than the tree holds "
        f"(sha256 {recorded[:12]} recorded, {now[:12]} now; files added or removed: "
        f"{changed or 'none'}): run make bench"
    )


def _package(tmp_path, files):
    for rel, text in files.items():
        path = tmp_path / "src" / "replicate" / rel
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text)
    return tmp_path


def test_kernel_hash_follows_the_kernel_sources_only(tmp_path):
    root = _package(
        tmp_path,
        {
            "lagrangian.py": "x = 1\n",
            "schemes/new_scheme.py": "y = 2\n",
            "studies/calibration.py": "w = 4\n",
            "figures/performance.py": "z = 3\n",
            "cli.py": "v = 5\n",
            "data.py": "u = 6\n",
        },
    )
    package = root / "src" / "replicate"
    names = [p.relative_to(package).as_posix() for p in provenance.kernel_sources(root)]
    assert names == ["lagrangian.py", "schemes/new_scheme.py", "studies/calibration.py"]
    before = provenance.kernel_sha256(root)
    assert before == provenance.kernel_sha256(root)  # deterministic
    for rel in ("figures/performance.py", "cli.py", "data.py"):
        (package / rel).write_text("changed = True\n")
    assert provenance.kernel_sha256(root) == before  # presentation and data code do not count
    for rel in ("lagrangian.py", "studies/calibration.py"):
        (package / rel).write_text("changed = True\n")
        assert provenance.kernel_sha256(root) != before
        before = provenance.kernel_sha256(root)
    (package / "lagrangian.py").rename(package / "paper.py")
    assert provenance.kernel_sha256(root) != before  # a rename changes it too


RUN = """
import sys
import replicate as rp
from replicate.cases import case
c = case(3)
for scheme in ("paper", "godunov"):
    rp.simulate(c.projectile, c.target, 400.0, forcing=c.forcing, scheme=scheme)
for name, module in sorted(sys.modules.items()):
    if name.startswith("replicate") and getattr(module, "__file__", None):
        print(module.__file__)
"""


def test_kernel_sources_cover_every_module_a_run_loads():
    """What the hash leaves out must be what nothing timed runs, or the data layer."""
    done = subprocess.run([sys.executable, "-c", RUN], check=False, capture_output=True, text=True)
    assert done.returncode == 0, done.stderr[-2000:]
    loaded = {Path(line).resolve() for line in done.stdout.split()}
    hashed = {p.resolve() for p in provenance.kernel_sources()}
    package = ROOT / "src" / "replicate"
    assert loaded and all(p.is_relative_to(package.resolve()) for p in loaded), loaded
    unhashed = {p.relative_to(package.resolve()).as_posix() for p in loaded - hashed}
    assert unhashed <= {"data.py", "datacheck.py"}, unhashed
    with pytest.raises(ValueError, match="root must be the repository root"):
        provenance.kernel_sources(ROOT / "book")


def test_results_record_commit_and_hash():
    prov = RESULTS["provenance"]
    assert len(prov["commit"]) == 40 and int(prov["commit"], 16) >= 0
    assert isinstance(prov["dirty"], bool)
    assert len(prov["kernel_sha256"]) == 64
    assert set(prov["dirty_kernel_sources"]) <= set(prov["kernel_sources"])


def _fake_clock(step_s):
    """A clock that only the timed call advances, by ``step_s`` per call: timings become exact."""
    now = [0.0]

    def call():
        now[0] += step_s

    return call, lambda: now[0]


def test_measure_uses_timeit_autorange_and_medians():
    call, clock = _fake_clock(1 / 64)  # binary-exact steps
    timed = harness.measure_alternating({"a": call}, repeats=3, clock=clock)["a"]
    # autorange tries 1, 2, 5, 10, 20 calls until a repeat lasts >= 0.2 s: 20 / 64 s
    assert timed["loops"] == 20
    assert timed["samples_s"] == [1 / 64] * 3 and timed["s"] == 1 / 64
    assert (
        harness.measure_alternating({"a": call}, repeats=2, number=7, clock=clock)["a"]["loops"]
        == 7
    )
    with pytest.raises(ValueError, match="repeats"):
        harness.measure_alternating({"a": call}, repeats=0, clock=clock)


def test_alternating_measurements_give_the_ratio():
    now = [0.0]

    def slow():
        now[0] += 0.5

    def fast():
        now[0] += 0.5 / 128

    timed = harness.measure_alternating(
        {"slow": slow, "fast": fast}, repeats=3, clock=lambda: now[0]
    )
    assert timed["slow"]["loops"] == 1
    r = harness.ratio(timed["slow"], timed["fast"])
    assert r["of_medians"] == pytest.approx(128.0, rel=1e-12)
    assert r["median_of_pairs"] == pytest.approx(128.0, rel=1e-12)


def test_reference_is_the_books_extrapolation():
    h = 0.1 / 2.0 ** np.arange(4)
    values = 0.7 + 0.2 * h**1.5
    ref = harness.reference(values)
    ex = convergence.extrapolate(values, harness.RATIO)
    assert ref == {"value": ex.value, "observed_order": ex.order, "status": "asymptotic"}
    assert ref["value"] == pytest.approx(0.7, rel=1e-12)
    erratic = harness.reference([1.0, 1.1, 1.05])
    assert erratic["status"] == "erratic" and erratic["observed_order"] is None  # JSON has no NaN


def test_figure_sweeps_count_the_figures_runs():
    from analysis.figures.depth import FIG5_VELOCITIES
    from analysis.figures.mass_loss import FIG4_VELOCITIES

    calls = harness.figure_sweeps()
    runs = {s: sum(len(c["v"]) for c in calls if c["scheme"] == s) for s in ("godunov", "paper")}
    # Fig. 4: both schemes with abrasion; Fig. 5: rigid and both schemes with abrasion; 2 cases
    assert runs["godunov"] == 2 * (len(FIG4_VELOCITIES) + 2 * len(FIG5_VELOCITIES))
    assert runs["paper"] == 2 * (len(FIG4_VELOCITIES) + len(FIG5_VELOCITIES))
    assert RESULTS["sweep"]["runs"] == runs
    for scheme, n in runs.items():
        per_call = [c["invalid_runs"] for c in RESULTS["sweep"]["calls"] if c["scheme"] == scheme]
        assert RESULTS["sweep"]["invalid_runs"][scheme] == sum(per_call) <= n


def test_work_precision_rows_carry_validity_and_the_books_reference():
    for meth in RESULTS["work_precision"]["methods"].values():
        rows = meth["rows"]
        assert all(isinstance(r["valid"], bool) for r in rows)
        for q in ("depth_m", "mass_loss"):
            ref = meth["reference"][q]
            ex = convergence.extrapolate([r[q] for r in rows], harness.RATIO)
            assert ref["status"] == ex.status and ref["value"] == ex.value


def test_report_and_tables_render_the_results():
    text = report.table(RESULTS)
    assert RESULTS["provenance"]["commit"][:12] in text
    assert "Targets" in text
    line = fp.provenance_summary(RESULTS)
    assert RESULTS["provenance"]["commit"][:12] in line
    verdicts = fp.target_verdicts(RESULTS)
    assert list(verdicts["verdict"]) == [
        "met" if t["met"] else "missed" for t in RESULTS["targets"]
    ]
    speed = fp.speed_table(RESULTS)
    ratio = RESULTS["single_run"]["ratio_baseline_to_paper"]
    assert f"{ratio:.0f}x" in set(speed["CPU time per run"])
    orders = fp.order_table(RESULTS)
    assert len(orders) == len(RESULTS["work_precision"]["methods"]) + 1
    assert len(fp.compile_table(RESULTS)) == 3
    for table in (verdicts, speed, orders):
        assert table.shape[1] <= 7


def test_figure_functions_take_the_parsed_results_only():
    with pytest.raises(TypeError, match="results must be the dict"):
        fp.fig_speed(ROOT / "benchmarks" / "results.json")


def test_invalid_runs_are_not_drawn():
    res = json.loads(json.dumps(RESULTS))
    rows = res["work_precision"]["methods"]["paper"]["rows"]
    rows[0]["valid"] = False

    fig, data = fp.fig_work_precision(res)
    plt.close(fig)
    first = data[data["method"] == res["work_precision"]["methods"]["paper"]["label"]].iloc[0]
    assert (
        not first["valid"]
        and math.isnan(first["depth_error"])
        and math.isnan(first["mass_loss_error"])
    )


def test_work_precision_figure_plots_the_errors_against_the_reference():
    fig, data = fp.fig_work_precision(RESULTS)
    plt.close(fig)
    wp = RESULTS["work_precision"]
    assert set(data["method"]) == {m["label"] for m in wp["methods"].values()}
    for meth in wp["methods"].values():
        d = data[data["method"] == meth["label"]]
        ref = meth["reference"]["depth_m"]["value"]
        err = np.abs(d["depth_m"] - ref) / abs(ref)
        plotted = d["depth_error"].to_numpy()
        drawn = np.isfinite(plotted)
        assert drawn.any()
        assert np.allclose(plotted[drawn], err[drawn], rtol=1e-12)
        assert d["default_numerics"].sum() <= 1
        assert (np.diff(d["steps"]) >= 0).all()  # finer dt, more steps
    mid = wp["methods"]["godunov_midpoint"]["reference"]["mass_loss"]["value"]
    assert math.isclose(mid, wp["mass_loss_exact"], rel_tol=1e-6)  # Eq. (4) holds


def test_spatial_and_scaling_figures_plot_the_stored_fits():
    fig, data = fp.fig_spatial_convergence(RESULTS)
    plt.close(fig)
    assert list(data["nodes"]) == [r["nodes"] for r in RESULTS["spatial"]["rows"]]
    fig, data = fp.fig_scaling(RESULTS)
    plt.close(fig)
    nodes = data["nodes"]
    for key, e in RESULTS["scaling"]["nodes"]["exponent_seconds_per_step"].items():
        d = nodes[nodes["implementation"].str.contains(key, regex=False)]
        big = d[d["nodes"] >= 64]
        slope = np.polyfit(np.log(big["nodes"]), np.log(big["cpu_s_per_step"]), 1)[0]
        assert math.isclose(slope, e["nodes_ge_64"], rel_tol=1e-9)
    assert np.allclose(nodes["cpu_s_per_step"], nodes["cpu_s"] / nodes["steps"], rtol=1e-12)


def test_speed_figure_gives_the_stored_ratio_and_counts():
    fig, data = fp.fig_speed(RESULTS)
    plt.close(fig)
    single = data[data["panel"] == "single run"].set_index("what")
    ratio = (
        single.loc["baseline (plain Python)", "cpu_s"]
        / single.loc["package, scheme='paper'", "cpu_s"]
    )
    assert math.isclose(ratio, RESULTS["single_run"]["ratio_baseline_to_paper"], rel_tol=1e-12)
    sweep = data[data["panel"] == "sweep"]
    assert sweep["runs"].sum() == sum(RESULTS["sweep"]["runs"].values())
    assert sweep["invalid_runs"].sum() == sum(RESULTS["sweep"]["invalid_runs"].values())
    speed = next(t for t in RESULTS["targets"] if t["name"] == "speedup")
    assert speed["met"] == (
        RESULTS["single_run"]["ratio_baseline_to_paper"] >= harness.TARGET_RATIO
    )
