"""Command line: ``python -m replicate simulate | sweep | data | digitize``.

Every subcommand lives here; the modules they call (:mod:`replicate.procedure`,
:mod:`replicate.data`, :mod:`replicate.digitize`) hold no command-line code.

Exit status: 0 on success; 2 with one line ``replicate: error: ...`` on bad input (bad arguments,
and every ``ValueError``/``TypeError`` raised by the package's own input checks); 1 with one
line ``replicate: internal error: ...`` and a hint to rerun with ``--debug`` on any other
exception; ``--debug`` shows the full traceback instead. ``data --check`` prints every problem of
the data package, one per line, and exits with 1 if there is any.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import traceback
from pathlib import Path
from typing import NoReturn

import numpy as np

from . import data, digitize
from .cases import case
from .procedure import SCHEMES, Numerics, simulate, sweep

#: Most runs one ``sweep`` may ask for.
MAX_RUNS = 10_000

_PACKAGE_DIR = Path(__file__).resolve().parent


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> NoReturn:  # one line, no usage dump
        raise SystemExit(_fail(message))


def _fail(message: str, kind: str = "error") -> int:
    print(f"replicate: {kind}: {message}", file=sys.stderr)
    return 2 if kind == "error" else 1


def parse_velocities(text: str) -> np.ndarray:
    """Velocities in m/s from ``START:STOP:STEP`` (STOP included) or a comma-separated list.

    Parameters
    ----------
    text : str
        ``"400:1200:50"`` or ``"450,612,821"``.

    Returns
    -------
    numpy.ndarray
        The velocities, m/s.

    Raises
    ------
    ValueError
        If the text is neither form, STEP is not > 0, STOP < START, or the range holds more
        than :data:`MAX_RUNS` velocities (checked before anything is allocated).
    """
    form = "START:STOP:STEP with STEP > 0 and STOP >= START, or a comma-separated list of m/s"
    try:
        parts = [float(x) for x in text.split(":" if ":" in text else ",")]
    except ValueError:
        raise ValueError(f"--velocities must be {form}, got {text!r}") from None
    if ":" in text:
        if len(parts) != 3 or not all(np.isfinite(parts)):
            raise ValueError(f"--velocities must be {form}, got {text!r}")
        start, stop, step = parts
        if not step > 0 or stop < start:
            raise ValueError(f"--velocities must be {form}, got {text!r}")
        count = int((stop - start) / step + 0.5) + 1
        if count > MAX_RUNS:
            raise ValueError(
                f"--velocities {text!r} asks for {count:,} runs, more than the {MAX_RUNS:,} "
                "allowed; use a larger STEP"
            )
        return np.arange(count) * step + start
    if len(parts) > MAX_RUNS:
        raise ValueError(f"--velocities lists {len(parts):,} values, more than {MAX_RUNS:,}")
    return np.array(parts)


def _writable(path: Path) -> Path:
    """Refuse an output path that cannot be written, before any run (names the path)."""
    parent = path.parent if str(path.parent) else Path(".")
    if path.is_dir():
        raise ValueError(f"--out {str(path)!r} is a directory; give a file name")
    if not parent.is_dir():
        raise ValueError(f"--out {str(path)!r}: the folder {str(parent)!r} does not exist")
    if not os.access(path if path.exists() else parent, os.W_OK):
        raise ValueError(f"--out {str(path)!r} cannot be written (permission denied)")
    return path


def _model_args(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--case", type=int, required=True, help="paper case: 3 or 5")
    parser.add_argument("--no-abrasion", action="store_true", help="rigid projectile")
    parser.add_argument("--scheme", choices=SCHEMES, default="godunov")
    parser.add_argument(
        "--friction", type=float, default=0.0, help="friction coefficient mu (default 0)"
    )
    parser.add_argument(
        "--dt", type=float, default=None, help="largest time step in s (default: the scheme's)"
    )
    parser.add_argument("--nodes", type=int, default=Numerics().nodes, help="cells on the nose")


def _setup(args: argparse.Namespace) -> tuple:
    c = case(args.case)
    kwargs = {
        "forcing": c.forcing,
        "abrasion": not args.no_abrasion,
        "friction": args.friction,
        "scheme": args.scheme,
        "numerics": Numerics(dt=args.dt, nodes=args.nodes),
    }
    return c, kwargs


def _simulate(args: argparse.Namespace) -> int:
    c, kwargs = _setup(args)
    res = simulate(c.projectile, c.target, args.velocity, **kwargs)
    out = {
        "case": c.number,
        "striking_velocity_m_s": res.velocity,
        "scheme": res.scheme,
        "abrasion": res.abrasion,
        "depth_m": res.depth,
        "tip_depth_m": res.tip_depth,
        "mass_loss": res.mass_loss,
        "final_mass_kg": float(res.m[-1]),
        "nose_length_m": res.nose.length,
        "duration_s": res.duration,
        "steps": res.steps,
        "reason": res.reason,
        "valid": res.valid,
    }
    if args.json:
        print(json.dumps(out))
    else:
        print(
            f"case {c.number}, Vs = {res.velocity:.1f} m/s, scheme {res.scheme}, "
            f"abrasion {'on' if res.abrasion else 'off'}: depth {res.depth:.4f} m "
            f"(tip {res.tip_depth:.4f} m), mass loss {100 * res.mass_loss:.3f} %, "
            f"nose length {1e3 * res.nose.length:.2f} mm, {res.reason} after "
            f"{1e3 * res.duration:.3f} ms ({res.steps} steps), "
            + ("valid" if res.valid else "NOT VALID (unphysical history: see reason)")
        )
    return 0


def _sweep(args: argparse.Namespace) -> int:
    velocities = parse_velocities(args.velocities)
    out = _writable(Path(args.out)) if args.out else None
    c, kwargs = _setup(args)
    table = sweep(c.projectile, c.target, velocities, **kwargs)
    table.insert(0, "case", c.number)
    invalid = int((~table["valid"]).sum())
    if out is None:
        print(table.to_csv(index=False), end="")
    else:
        table.to_csv(out, index=False)
        print(f"wrote {len(table)} rows to {out}")
    if invalid:
        print(
            f"replicate: warning: {invalid} of {len(table)} runs are not valid (column valid, "
            "reason)",
            file=sys.stderr,
        )
    return 0


def _data(args: argparse.Namespace) -> int:
    ddir = args.data_dir or data.DATA_DIR
    if args.check:
        try:
            counts = data.validate(ddir)
        except ValueError as exc:
            problems = str(exc).splitlines()
            for line in problems:
                print(f"replicate: data: {line}", file=sys.stderr)
            print(f"replicate: data: {len(problems)} problem(s) in {ddir}", file=sys.stderr)
            return 1
        print(
            f"data OK: {data.DESCRIPTOR} and {len(counts)} tables in {ddir} are valid ("
            + ", ".join(f"{n} {k} rows" for n, k in counts.items())
            + ")"
        )
        return 0
    for t in data.describe(ddir).itertuples(index=False):
        print(f"{t.name:<22} {t.rows:>4} rows  {t.path}: {t.title}")
        for s in t.sources.split(" | "):
            print(f"{'':<22}   source: {s}")
    return 0


def _digitize(args: argparse.Namespace) -> int:
    rows = digitize.import_wpd(
        args.file,
        args.set_name,
        args.source,
        x=args.x,
        x_unit=args.x_unit,
        y_unit=args.y_unit,
        paper_case=args.paper_case,
        reference_key=args.reference_key,
        data_dir=args.data_dir,
        dry_run=args.dry_run,
        figure=args.figure,
    )
    for r in rows.itertuples(index=False):
        print(
            f"  line {r.input_line}: Vs = {r.striking_velocity_m_s:.6g} m/s, "
            f"dm/m0 = {r.mass_loss:.6g}"
        )
    target = Path(args.data_dir or data.DATA_DIR) / "mass_loss.csv"
    if args.dry_run:
        print(f"dry run: {len(rows)} rows from {args.file} are valid; {target} not changed")
    else:
        print(f"appended {len(rows)} rows from {args.file} (set {args.set_name}) to {target}")
    return 0


def _data_dir_arg(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--data-dir",
        type=Path,
        default=None,
        metavar="DIR",
        help="data folder (default: the package's data)",
    )


def _add_data(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "data",
        help="list the data tables (rows, sources) or check them",
        description="List the tables of the data package with their row counts and sources, "
        "or check the whole package (Table Schema with frictionless, then plausibility and "
        "cross-table checks) with --check.",
    )
    p.add_argument(
        "--check", action="store_true", help="validate everything; exit status 1 on any problem"
    )
    _data_dir_arg(p)
    p.set_defaults(func=_data)


def _add_digitize(sub: argparse._SubParsersAction) -> None:
    units = sorted({u for d in digitize.X_UNITS.values() for u in d})
    p = sub.add_parser(
        "digitize",
        help="import a WebPlotDigitizer CSV of dm/m0 against Vs into mass_loss.csv",
        description="Import a WebPlotDigitizer CSV export (two columns x, y) of a calibrated plot "
        "of the relative mass loss dm/m0 against the striking velocity Vs or Vs^2 into the data "
        "package's mass_loss.csv, with its provenance. Everything is checked before anything is "
        "written; the file is replaced atomically.",
    )
    p.add_argument("file", type=Path, help="the WebPlotDigitizer CSV export")
    p.add_argument("--set", dest="set_name", required=True, metavar="NAME", help="set of shots.csv")
    p.add_argument("--source", required=True, help="where the numbers were digitized from")
    p.add_argument(
        "--x",
        choices=list(digitize.X_UNITS),
        default="velocity",
        help="x axis quantity (default velocity)",
    )
    p.add_argument("--x-unit", choices=units, default="m/s", help="unit of x (default m/s)")
    p.add_argument(
        "--y-unit",
        choices=list(digitize.Y_UNITS),
        default="fraction",
        help="unit of dm/m0 (default fraction)",
    )
    p.add_argument(
        "--case",
        dest="paper_case",
        type=int,
        default=None,
        metavar="N",
        help="the paper's case (default: the set's)",
    )
    p.add_argument(
        "--reference-key", default=None, metavar="KEY", help="BibTeX key (default: the set's)"
    )
    p.add_argument("--figure", default=None, help="figure digitized, e.g. 'paper Fig. 4(a)'")
    p.add_argument("--dry-run", action="store_true", help="check only, write nothing")
    _data_dir_arg(p)
    p.set_defaults(func=_digitize)


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of ``python -m replicate`` with its four subcommands."""
    parser = _Parser(
        prog="python -m replicate",
        description="Abrasion of ogive-nose projectiles in concrete: the paper's procedure.",
    )
    parser.add_argument("--debug", action="store_true", help="show tracebacks of internal errors")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)
    p = sub.add_parser("simulate", help="one penetration of a paper case")
    _model_args(p)
    p.add_argument("--velocity", type=float, required=True, help="striking velocity in m/s")
    p.add_argument("--json", action="store_true", help="print the result as JSON")
    p.set_defaults(func=_simulate)
    p = sub.add_parser("sweep", help="penetrations over a range of striking velocities")
    _model_args(p)
    p.add_argument("--velocities", required=True, help="START:STOP:STEP or a list, in m/s")
    p.add_argument("--out", help="CSV file to write (default: standard output)")
    p.set_defaults(func=_sweep)
    _add_data(sub)
    _add_digitize(sub)
    return parser


def _raised_by_package(exc: BaseException) -> bool:
    """True if the innermost frame that raised ``exc`` is code of this package (an input check)."""
    tb = exc.__traceback__
    while tb is not None and tb.tb_next is not None:
        tb = tb.tb_next
    return tb is not None and Path(tb.tb_frame.f_code.co_filename).resolve().is_relative_to(
        _PACKAGE_DIR
    )


def main(argv: list[str] | None = None) -> int:
    """Run the command line; return the exit status (see the module docstring).

    Parameters
    ----------
    argv : list of str, optional
        Arguments without the program name; defaults to ``sys.argv[1:]``.

    Returns
    -------
    int
        0 on success, 2 on bad input, 1 on an internal error or an invalid data package.
    """
    argv = sys.argv[1:] if argv is None else list(argv)
    debug = "--debug" in argv  # accepted anywhere on the line, not only before the subcommand
    argv = [a for a in argv if a != "--debug"]
    try:
        args = build_parser().parse_args(argv)
        return args.func(args)
    except SystemExit as exc:
        return exc.code if isinstance(exc.code, int) else _fail(str(exc.code))
    except (ValueError, TypeError) as exc:
        if debug or not _raised_by_package(exc):
            if debug:
                raise
            return _internal(exc)
        return _fail(str(exc).splitlines()[0] if str(exc) else type(exc).__name__)
    except Exception as exc:  # one line instead of a traceback, unless --debug
        if debug:
            raise
        return _internal(exc)


def _internal(exc: BaseException) -> int:
    where = traceback.extract_tb(exc.__traceback__)[-1] if exc.__traceback__ else None
    at = f" at {Path(where.filename).name}:{where.lineno}" if where else ""
    first = str(exc).splitlines()[0] if str(exc) else ""
    return _fail(
        f"{type(exc).__name__}{at}: {first} (rerun with --debug for the traceback)",
        kind="internal error",
    )
