"""The summary ``make bench`` prints: Markdown tables of ``benchmarks/results.json``.

The performance appendix of the book draws and tabulates the same file itself
(:mod:`analysis.figures.performance`); this text is for the terminal.
"""

from __future__ import annotations


def _row(*cells) -> str:
    return "| " + " | ".join(str(c) for c in cells) + " |"


def _head(*cells) -> list[str]:
    return [_row(*cells), "|" + "---|" * len(cells)]


def _ms(x: float) -> str:
    return f"{1e3 * x:.3g} ms"


def _order(x: float | None) -> str:
    return "n/a" if x is None else f"{x:.2f}"


def _provenance(res: dict) -> list[str]:
    prov = res["provenance"]
    dirty = ", uncommitted changes in the tree" if prov["dirty"] else ""
    kernels = prov["dirty_kernel_sources"]
    changed = f" (kernel sources changed: {', '.join(kernels)})" if kernels else ""
    return [
        (
            f"Commit {prov['commit'][:12]}{dirty}{changed}; kernel sources sha256 "
            f"{prov['kernel_sha256'][:16]}"
        )
    ]


def _machine(res: dict) -> list[str]:
    mach, ver = res["machine"], res["machine"]["versions"]
    return [
        (
            f"Machine: {mach['cpu_model']}, {mach['cores']} cores, Python {mach['python']}, "
            f"numpy {ver['numpy']}, numba {ver['numba']}, pandas {ver['pandas']}"
        ),
        (
            f"Load average at start/end: {mach['load_average_start'][0]:.2f} / "
            f"{mach['load_average_end'][0]:.2f}"
        ),
    ]


def _single(res: dict) -> list[str]:
    s, comp = res["single_run"], res["compile"]
    pn, gn = s["paper_numerics"], s["godunov_numerics"]
    paper_num = f"dt {pn['dt_s']:.3g} s, {pn['nodes']} nodes"
    return [
        (
            f"Single run, case {s['case']} at {s['velocity_m_s']:.0f} m/s, with abrasion "
            f"(CPU time, median of {res['settings']['repeats']}, timed in turn)"
        ),
        *_head("what", "numerics", "CPU time per run"),
        _row("baseline (plain Python)", paper_num, f"{s['baseline_s']:.3g} s"),
        _row("package, scheme='paper'", paper_num, _ms(s["package_paper_s"])),
        _row(
            "package, scheme='godunov' (default)",
            f"dt <= {gn['dt_s']:.3g} s, {gn['nodes']} nodes, {gn['integrator']}",
            _ms(s["godunov_s"]),
        ),
        _row(
            "ratio baseline / paper (identical numerics)",
            "",
            f"{s['ratio_baseline_to_paper']:.1f}x (median of pairs {s['ratio_median_of_pairs']:.1f}x)",
        ),
        _row(
            "ratio baseline / godunov (each at its defaults)",
            "",
            f"{s['ratio_baseline_to_godunov']:.0f}x",
        ),
        _row(
            "baseline vs package (paper): relative difference",
            "",
            f"depth {s['agreement_rel']['depth']:.1e}, mass loss {s['agreement_rel']['mass_loss']:.1e}",
        ),
        "",
        "First calls (compile or cache load), wall time",
        *_head("what", "s"),
        _row(
            "first call in this process, paper / godunov (numba cache as found)",
            f"{comp['first_call_s']['paper']:.3g} / {comp['first_call_s']['godunov']:.3g}",
        ),
        _row(
            "fresh interpreter, empty numba cache: import replicate",
            f"{comp['cold']['import_s']:.3g}",
        ),
        _row(
            "fresh interpreter, empty numba cache: first call paper / godunov",
            f"{comp['cold']['paper_first_call_s']:.3g} / {comp['cold']['godunov_first_call_s']:.3g}",
        ),
    ]


def _sweep(res: dict) -> list[str]:
    sw = res["sweep"]
    lines = [
        (
            "The rp.sweep calls behind Figs. 4 and 5 (cases 3 and 5, default numerics), CPU time, "
            f"median of {res['settings']['repeats']}"
        ),
        *_head("scheme", "runs", "CPU s"),
    ]
    for scheme in ("godunov", "paper"):
        lines.append(_row(scheme, sw["runs"][scheme], f"{sw[scheme + '_s']:.3g}"))
    return lines


def _work_precision(res: dict) -> list[str]:
    wp = res["work_precision"]
    lines = [
        (
            f"Work-precision, case {wp['case']} at {wp['velocity_m_s']:.0f} m/s, {wp['nodes']} nodes "
            "(relative error against the reference extrapolated in dt)"
        ),
        *_head(
            "method",
            "dt (s)",
            "steps",
            "valid",
            "CPU time per run",
            "depth error",
            "mass-loss error",
        ),
    ]
    for meth in wp["methods"].values():
        for r in meth["rows"]:
            lines.append(
                _row(
                    meth["label"],
                    f"{r['dt_s']:.3g}",
                    r["steps"],
                    r["valid"],
                    _ms(r["seconds"]),
                    f"{r['depth_error']:.2e}",
                    f"{r['mass_loss_error']:.2e}",
                )
            )
    lines += [
        "",
        *_head(
            "method",
            "reference (depth, mass loss)",
            "observed order",
            "fitted order",
            "cheapest valid run within 0.1 %",
        ),
    ]
    for meth in wp["methods"].values():
        ch, ref, fit = meth["cheapest_within_tol"], meth["reference"], meth["fitted_order"]
        cheap = "none" if ch is None else f"dt {ch['dt_s']:.3g} s: {_ms(ch['seconds'])}"
        lines.append(
            _row(
                meth["label"],
                f"{ref['depth_m']['status']}, {ref['mass_loss']['status']}",
                f"{_order(ref['depth_m']['observed_order'])}, "
                f"{_order(ref['mass_loss']['observed_order'])}",
                f"{_order(fit['depth'])}, {_order(fit['mass_loss'])}",
                cheap,
            )
        )
    return lines


def _space(res: dict) -> list[str]:
    sp = res["spatial"]
    lines = [
        (
            f"Spatial convergence of godunov (midpoint, dt {sp['dt_s']:.3g} s), reference extrapolated "
            "in nodes"
        ),
        *_head(
            "nodes", "steps", "CPU time per run", "depth error", "mass-loss error", "vs exact law"
        ),
    ]
    for r in sp["rows"]:
        lines.append(
            _row(
                r["nodes"],
                r["steps"],
                _ms(r["seconds"]),
                f"{r['depth_error']:.2e}",
                f"{r['mass_loss_error']:.2e}",
                f"{r['mass_loss_error_vs_exact']:.2e}",
            )
        )
    ref = sp["reference"]
    lines.append(
        f"Observed order in nodes: depth {_order(ref['depth_m']['observed_order'])} "
        f"({ref['depth_m']['status']}; fit {_order(sp['fitted_order']['depth'])}), mass loss "
        f"{_order(ref['mass_loss']['observed_order'])} ({ref['mass_loss']['status']})"
    )
    return lines


def _scaling(res: dict) -> list[str]:
    sc, wp = res["scaling"], res["work_precision"]
    ne, se = sc["nodes"]["exponent_seconds_per_step"], sc["steps"]["exponent_seconds_per_run"]
    lines = [
        (
            f"Scaling (cost per step against nodes at dt {sc['nodes']['dt_s']:.3g} s; cost per run "
            f"against steps at {sc['steps']['nodes']} nodes)"
        ),
        *_head("what", "exponent (all sizes)", "exponent (>= 64 nodes)"),
    ]
    for k, e in ne.items():
        lines.append(_row(f"s/step vs nodes: {k}", f"{e['all']:.2f}", f"{e['nodes_ge_64']:.2f}"))
    for k, e in se.items():
        lines.append(_row(f"s/run vs steps: {wp['methods'][k]['label']}", f"{e:.2f}", ""))
    by = {
        k: {r["nodes"]: r["seconds_per_step"] for r in rs} for k, rs in sc["nodes"]["rows"].items()
    }
    sizes = sorted({n for rows in by.values() for n in rows})
    lines += ["", *_head("nodes", *(f"{k} s/step" for k in by))]
    for n in sizes:
        lines.append(_row(n, *(f"{by[k][n]:.3g}" if n in by[k] else "" for k in by)))
    return lines


def _check(res: dict) -> list[str]:
    cc = res["convergence_check"]
    lines = [
        (
            "Convergence of the default scheme at its defaults (against references extrapolated in "
            "nodes; rigid: exact)"
        ),
        *_head("case", "velocity (m/s)", "abrasion", "valid", "depth error", "mass-loss error"),
    ]
    for p in cc["points"]:
        lines.append(
            _row(
                p["case"],
                f"{p['velocity_m_s']:.0f}",
                p["abrasion"],
                p["valid"],
                f"{p['depth_error']:.2e}",
                f"{p['mass_loss_error']:.2e}",
            )
        )
    return lines


def _grid(res: dict) -> list[str]:
    grid = res["calibration_grid"]
    return [
        (
            f"Calibration grid, series {grid['series']!r}: {grid['grid'][0]} x {grid['grid'][1]} "
            f"(A, kappa) points, {grid['runs']} runs; wall time, median of {grid['repeats']}"
        ),
        *_head("how", "wall s", "ratio to 1 worker"),
        _row("1 worker", f"{grid['serial_s']:.3g}", ""),
        _row(
            f"new pool of {grid['workers']}",
            f"{grid['new_pool_s']:.3g}",
            f"{grid['ratio_serial_to_new_pool']:.2f}x",
        ),
        _row(
            f"warm pool of {grid['workers']}",
            f"{grid['warm_pool_s']:.3g}",
            f"{grid['ratio_serial_to_warm_pool']:.2f}x",
        ),
        f"Same log-likelihood with and without the pool: {grid['same_loglik']}",
    ]


def _targets(res: dict) -> list[str]:
    lines = ["Targets (CPU times)", *_head("target", "value", "limit", "verdict")]
    for t in res["targets"]:
        if t["unit"] == "x":
            val, lim = f"{t['value']:.1f}x", f">= {t['limit']:g}x"
        else:
            val, lim = f"{t['value']:.3g} {t['unit']}", f"{t['limit']:g} {t['unit']}"
        lines.append(_row(t["name"], val, lim, "met" if t["met"] else "MISSED"))
    return lines


def table(res: dict) -> str:
    """The whole summary of one ``results.json`` as Markdown text."""
    sections = (_provenance, _machine, _single, _sweep, _work_precision, _space, _scaling, _check)
    lines = []
    for section in (*sections, _grid, _targets):
        lines += [*section(res), ""]
    lines.append(f"Whole benchmark: {res['bench_seconds']:.0f} s")
    return "\n".join(lines)
