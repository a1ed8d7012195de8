"""Command line: ``python -m replicate simulate | sweep | predict | data``.

Exit status: 0 on success; 2 with one line ``replicate: error: ...`` on bad input (bad arguments,
a ``ValueError``/``TypeError`` raised by the package's own input checks, sizes that do not fit in
memory); 1 with one line ``replicate: internal error: ...`` on any other exception (``--debug``
shows the traceback). ``data --check`` prints every problem of the data package, one per line,
and exits with 1 if there is any. :class:`replicate.predict.RangeWarning` s go to stderr.
"""

from __future__ import annotations

import argparse
import inspect
import json
import os
import sys
import tempfile
import textwrap
import tomllib
import traceback
import warnings
from pathlib import Path
from typing import NoReturn

import numpy as np
import pandas as pd

from . import __version__, data
from . import _validate as check
from .cases import case
from .forcing import Forcing
from .geometry import Projectile
from .predict import COLUMNS, MODELS, PRESETS, REQUIRED, RangeWarning, error_summary, predict
from .procedure import LAWS, LOADS, MAX_RUNS, SCHEMES, Numerics, simulate, sweep
from .schemes import SCHEMES as SCHEME_CLASSES
from .schemes.base import Range
from .target import Target

_PACKAGE_DIR = Path(__file__).resolve().parent


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> NoReturn:  # one line, no usage dump
        raise SystemExit(_say(message))


def _say(message: str, kind: str = "error") -> int:
    """Print one line ``replicate: kind: message`` on stderr; return the exit status of ``kind``."""
    print(f"replicate: {kind}: {message}", file=sys.stderr)
    return {"error": 2, "internal error": 1}.get(kind, 0)


def parse_velocities(text: str) -> np.ndarray:
    """Velocities in m/s from ``START:STOP:STEP`` (STOP included) or a comma-separated list, at
    most :data:`replicate.procedure.MAX_RUNS` of them (counted before anything is allocated)."""
    ranged = ":" in text
    try:
        parts = [float(x) for x in text.split(":" if ranged else ",")]
    except ValueError:
        parts = []
    if parts and not ranged and len(parts) > MAX_RUNS:
        raise ValueError(f"--velocities-m-s lists {len(parts):,} values, more than {MAX_RUNS:,}")
    if parts and not ranged:
        return np.array(parts)
    if len(parts) != 3 or not all(np.isfinite(parts)) or not parts[2] > 0 or parts[1] < parts[0]:
        raise ValueError(
            "--velocities-m-s must be START:STOP:STEP with STEP > 0 and STOP >= START, or a "
            f"comma-separated list of m/s, got {text!r}"
        )
    start, stop, step = parts
    count = (stop - start) / step + 1.5  # inf for 1e308/1e-300: compare before int()
    if not count <= MAX_RUNS + 1:
        many = f"{int(count):,}" if np.isfinite(count) else "infinitely many"
        raise ValueError(
            f"--velocities-m-s {text!r} asks for {many} runs, more than the {MAX_RUNS:,} "
            "allowed; use a larger STEP"
        )
    return np.arange(int(count)) * step + start


def _writable(path: str) -> Path:
    """Refuse an output path that cannot be written, before any run, by opening it (an existing
    file for appending, else a temporary file beside it): ``os.access`` says yes to root."""
    path = Path(path)
    name = f"--out {str(path)!r}"
    if path.is_dir():
        raise ValueError(f"{name} is a directory; give a file name")
    if not path.parent.is_dir():
        raise ValueError(f"{name}: the folder {str(path.parent)!r} does not exist")
    try:
        with path.open("ab") if path.exists() else tempfile.TemporaryFile(dir=path.parent):
            pass
    except OSError as exc:
        raise ValueError(f"{name} cannot be written ({exc.strerror})") from None
    return path


#: Values taken where a projectile input is not given (predict's defaults, in the options' units).
DEFAULTS = {c.lower(): spec[3] for c, spec in COLUMNS.items() if spec[4:]} | {"tip_radius_mm": 0.0}
#: Model inputs given as options or input-file keys: key -> (object, field, factor to SI, help).
INPUTS = {
    "mass_kg": ("projectile", "mass", 1.0, "projectile mass in kg"),
    "diameter_mm": ("projectile", "diameter", 1e-3, "shank diameter in mm"),
    "length_mm": ("projectile", "length", 1e-3, "overall length in mm"),
    "crh": ("projectile", "crh", 1.0, "caliber radius head of the ogive (>= 0.5)"),
    "projectile_density_kg_m3": ("projectile", "density", 1.0, "steel density in kg/m^3"),
    "yield_mpa": ("projectile", "yield_strength", 1e6, "projectile yield strength in MPa"),
    "tip_radius_mm": ("projectile", "tip_radius", 1e-3, "rounded-tip radius in mm"),
    "fc_mpa": ("target", "strength", 1e6, "unconfined compressive strength f_c in MPa"),
    "target_density_kg_m3": ("target", "density", 1.0, "target density in kg/m^3"),
    "moh": ("target", "mohs", 1.0, "Mohs hardness of the aggregate, 1-10 (3 limestone, 7 quartz)"),
    "forcing_a_mpa": ("forcing", "A", 1e6, "Eq. (17) A in MPa (default: S f_c, Forrestal)"),
    "forcing_b_pa_s_m": ("forcing", "B", 1.0, "Eq. (17) B in Pa s/m (default 0)"),
    "forcing_c_kg_m3": ("forcing", "C", 1.0, "Eq. (17) C in kg/m^3 (default: target density)"),
    "dt_s": ("numerics", "dt", 1.0, "largest time step in s (default: the scheme's)"),
    "t_max_s": ("numerics", "t_max", 1.0, f"time limit in s (default {Numerics().t_max:g})"),
}
#: Keyword options of replicate.simulate (its own defaults apply where one is not given).
_OPTIONS = {
    n: p for n, p in inspect.signature(simulate).parameters.items() if p.kind == p.KEYWORD_ONLY
}
#: Every scheme's own options: name -> (scheme, spec); simulate refuses those of another scheme.
_SCHEME_OPTIONS = {n: (s, spec) for s, m in SCHEME_CLASSES.items() for n, spec in m.options.items()}
#: simulate's and sweep's velocity options: command -> (key, example, help).
_VELOCITY = {
    "simulate": ("velocity_m_s", "800", "striking velocity in m/s"),
    "sweep": ("velocities_m_s", "400:1200:50", "START:STOP:STEP or a list, in m/s"),
}
_EXAMPLES = """examples:
  python -m replicate {cmd} --case 3 {v}
  python -m replicate {cmd} --mass-kg 0.9 --diameter-mm 26.9 --length-mm 242 --crh 2 \\
      --fc-mpa 40 --target-density-kg-m3 2370 --moh 5 --crater {v}
  python -m replicate {cmd} --input shot.toml {v}   (keys: the options' names, mass_kg = 0.9)
"""


def _setup(args: argparse.Namespace) -> tuple:
    """(projectile, target, keyword arguments of simulate, inputs in the options' units, velocity):
    from the command line, else the input file, else the case, else the defaults."""
    table, path = {}, args.input
    if path:  # a flat table (.toml or .json), keys normalised like option names
        try:
            text = path.read_text(encoding="utf-8")
            table = tomllib.loads(text) if path.suffix == ".toml" else json.loads(text)
        except (OSError, UnicodeDecodeError, tomllib.TOMLDecodeError, json.JSONDecodeError) as exc:
            raise ValueError(f"--input {str(path)!r}: {exc}") from None
        if path.suffix not in (".toml", ".json") or not isinstance(table, dict):
            raise ValueError(f"--input {str(path)!r} must be a .toml or .json table of key = value")
    for key, value in table.items():  # one input file serves both commands' velocity keys
        key = key.lower().replace("-", "_")
        if key not in {*vars(args), *(k for k, *_ in _VELOCITY.values())}:
            raise ValueError(f"--input: unknown key {key!r} (see --help for the keys)")
        if getattr(args, key, 0) is None:  # the command line wins
            setattr(args, key, value)
    values = dict(DEFAULTS)
    if args.case is not None:
        c = case(args.case)
        for key, (obj, field, factor, _) in INPUTS.items():
            value = getattr(getattr(c, obj, None), field, None)  # a Case has no numerics
            if value is not None:
                values[key] = value / factor
    values.update({k: getattr(args, k) for k in INPUTS if getattr(args, k) is not None})
    for key in [c.lower() for c in REQUIRED if c != "velocity_m_s"]:
        if key not in values:
            raise ValueError(f"--{key.replace('_', '-')} is required (or --case, --input)")
    parts = {obj: {} for obj, *_ in INPUTS.values()}
    for key, value in values.items():
        obj, field, factor, _ = INPUTS[key]
        parts[obj][field] = check.finite(key, value) * factor
    projectile, target = Projectile(**parts["projectile"]), Target(**parts["target"])
    names = [*_OPTIONS, *_SCHEME_OPTIONS]
    kwargs = {k: getattr(args, k) for k in names if getattr(args, k, None) is not None}
    if parts["forcing"]:
        if "A" not in parts["forcing"]:
            raise ValueError("--forcing-a-mpa is required when --forcing-b/c are given")
        kwargs["forcing"] = Forcing(**{"C": target.density, **parts["forcing"]})
    numerics = {k: getattr(args, k) for k in ("nodes", "max_steps")} | parts["numerics"]
    kwargs["numerics"] = Numerics(**{k: v for k, v in numerics.items() if v is not None})
    inputs = {**values, **{k: v for k, v in vars(args).items() if k in _OPTIONS and v is not None}}
    key, _, text = _VELOCITY[args.command]
    velocity = getattr(args, key)
    if velocity is None:
        raise ValueError(f"--{key.replace('_', '-')} is required ({text})")
    if args.command == "sweep":  # text, or a number or list from an input file
        velocity = parse_velocities(",".join(map(str, np.atleast_1d(velocity))))
    _announce_compile(kwargs.get("scheme", _OPTIONS["scheme"].default))
    return projectile, target, kwargs, inputs, velocity


def _announce_compile(scheme: str) -> None:
    """Say on stderr that numba is compiling, when no cached kernel of ``scheme`` exists."""
    roots = [_PACKAGE_DIR / "schemes" / "__pycache__", Path.home() / ".cache" / "numba"]
    roots += [Path(os.environ["NUMBA_CACHE_DIR"])] if os.environ.get("NUMBA_CACHE_DIR") else []
    cached = any(next(root.rglob(f"{scheme}.*.nbi"), None) for root in roots if root.is_dir())
    if scheme in SCHEMES and not cached:  # an unknown scheme is refused before any compiling
        note = "compiling the numerical kernels (first run only, a few seconds) ..."
        print(f"replicate: {note}", file=sys.stderr)


def _simulate(args: argparse.Namespace) -> int:
    projectile, target, kwargs, _, velocity = _setup(args)
    res = simulate(projectile, target, velocity, **kwargs)
    for text in res.warnings:  # a valid run the numerics or the scheme may misrepresent
        _say(text, "warning")
    if args.json:
        out = {"case": args.case} if args.case is not None else {}
        print(json.dumps(out | res.to_dict(history=args.history)))
        return 0
    print(
        ("" if args.case is None else f"case {args.case}, ")
        + f"Vs = {res.velocity:.1f} m/s, scheme {res.scheme}, "
        f"abrasion {'on' if res.abrasion else 'off'}: depth {res.depth:.4f} m "
        f"(tip {res.tip_depth:.4f} m), mass loss {100 * res.mass_loss:.3f} %, "
        f"nose length {1e3 * res.nose.length:.2f} mm, {res.reason} after "
        f"{1e3 * res.duration:.3f} ms ({res.steps} steps), "
        + ("valid" if res.valid else "NOT VALID (unphysical history: see reason)")
    )
    return 0


def _sweep(args: argparse.Namespace) -> int:
    projectile, target, kwargs, inputs, velocities = _setup(args)
    table = sweep(projectile, target, velocities, **kwargs)
    if args.case is not None:
        table.insert(0, "case", args.case)
    text = table.to_csv(index=False)
    if args.json:
        runs = json.loads(table.to_json(orient="records"))
        text = json.dumps({"inputs": inputs, "runs": runs}) + "\n"
    _write(text, args.out, len(table))
    invalid = int((~table["valid"]).sum())
    if invalid:
        _say(f"{invalid} of {len(table)} runs are not valid (column valid, reason)", "warning")
    return 0


def _write(text: str, out: Path | None, rows: int) -> None:
    if out is None:
        print(text, end="")
    else:
        out.write_text(text)
        print(f"wrote {rows} rows to {out}")


def _predict(args: argparse.Namespace) -> int:
    path = args.shots
    if not path.is_file():
        raise ValueError(f"{str(path)!r}: {'is a directory' if path.is_dir() else 'no such file'}")
    try:
        shots = pd.read_csv(path, dtype=str, keep_default_na=False)
    except (pd.errors.ParserError, pd.errors.EmptyDataError, UnicodeDecodeError) as exc:
        raise ValueError(f"{str(path)!r} is not a readable CSV: {exc}") from None
    models = [m.strip() for m in args.models.split(",")]
    preset = None if args.preset == "none" else args.preset
    if any(MODELS[m][1] for m in [*models, *PRESETS.get(preset, ())] if m in MODELS):
        _announce_compile("godunov")
    table = predict(shots, models, preset=preset)
    _write(table.to_csv(index=False), args.out, len(table))
    summary = error_summary(table)
    stream = sys.stdout if args.out is not None else sys.stderr
    if len(summary):
        print("errors against depth_mm (100 (predicted - measured) / measured):", file=stream)
    for r in summary.itertuples(index=False):
        row = f"  {r.column:<32} n = {r.n:<4} mean |error| {r.mean_abs_error_pct:6.1f} %  "
        print(row + f"bias {r.bias_pct:+6.1f} %", file=stream)
    return 0


def _data(args: argparse.Namespace) -> int:
    ddir = args.data_dir or data.DATA_DIR
    if not args.check:
        for t in data.describe(ddir).itertuples(index=False):
            print(f"{t.name:<22} {t.rows:>4} rows  {t.path}: {t.title}")
            for s in t.sources.split(" | "):
                print(f"{'':<22}   source: {s}")
        return 0
    try:
        counts = data.validate(ddir)
    except ValueError as exc:
        problems = str(exc).splitlines()
        for line in [*problems, f"{len(problems)} problem(s) in {ddir}"]:
            _say(line, "data")
        return 1
    rows = ", ".join(f"{n} {k} rows" for n, k in counts.items())
    print(f"data OK: {data.DESCRIPTOR} and {len(counts)} tables in {ddir} are valid ({rows})")
    return 0


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of ``python -m replicate`` with its four subcommands."""
    parser = _Parser(
        prog="python -m replicate",
        description="Abrasion of ogive-nose projectiles in concrete: the paper's procedure, for "
        "its cases or any projectile and target, and depth predictions for a table of shots.",
        allow_abbrev=False,
    )
    parser.add_argument("--version", action="version", version=f"replicate {__version__}")
    parser.add_argument("--debug", action="store_true", help="show tracebacks of internal errors")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)
    raw = {"formatter_class": argparse.RawDescriptionHelpFormatter, "allow_abbrev": False}
    for cmd, what in (
        ("simulate", "one penetration of any projectile and target (or a paper case)"),
        ("sweep", "penetrations over a range of striking velocities"),
    ):
        key, example, text = _VELOCITY[cmd]
        flag = "--" + key.replace("_", "-")
        epilog = _EXAMPLES.format(cmd=cmd, v=f"{flag} {example}")
        p = sub.add_parser(cmd, help=what, epilog=epilog, **raw)
        add = p.add_argument  # the options from INPUTS and simulate's signature
        add("--case", type=int, metavar="N", help="start from the paper's case 3 or 5")
        add("--input", type=Path, metavar="FILE", help="TOML or JSON file of inputs")
        for name, (*_, info) in INPUTS.items():
            info += f" (default {DEFAULTS[name]:g})" if name in DEFAULTS else ""
            add("--" + name.replace("_", "-"), type=float, metavar="X", help=info)
        add("--no-abrasion", dest="abrasion", action="store_const", const=False, help="rigid nose")
        add("--crater", action="store_const", const=True, help="Forrestal's crater")
        default = {k: p.default for k, p in _OPTIONS.items()} | vars(Numerics())
        for name, allowed in {"scheme": SCHEMES, "law": LAWS, "load": LOADS}.items():
            add(f"--{name}", choices=allowed, help=f"(default {default[name]})")
        for name, info in {"p": "Eq. (2) p", "q": "Eq. (2) q", "friction": "mu"}.items():
            add(f"--{name}", type=float, metavar="X", help=f"{info} (default {default[name]:g})")
        for name, (scheme, spec) in _SCHEME_OPTIONS.items():
            kind = {"type": float, "metavar": "X"} if isinstance(spec, Range) else {"choices": spec}
            add(f"--{name}", help=f"option of --scheme {scheme} (default {spec[0]})", **kind)
        for n in ("nodes", "max_steps"):
            add(f"--{n}".replace("_", "-"), type=int, metavar="N", help=f"(default {default[n]})")
        add("--json", action="store_true", help="print JSON")
        add(flag, type=float if cmd == "simulate" else str, metavar="V", help=text)
    sub.choices["simulate"].add_argument(
        "--history", action="store_true", help="with --json: histories"
    )
    sub.choices["sweep"].add_argument("--out", help="file to write (default: standard output)")
    p = sub.add_parser(
        "predict",
        help="depth predictions for a CSV of your own shots",
        description=textwrap.fill(
            "Predict the depth of every shot of a CSV file with several models (replicate.predict: "
            "the same numbers from Python). Columns, units in their names: required "
            f"{', '.join(REQUIRED)}; optional id, depth_mm (measured: prints the errors), moh "
            "(missing: both ends of a band reported), "
            f"{', '.join(c for c, spec in COLUMNS.items() if spec[4:])} (missing: the paper's "
            "steel). Others are carried through. Warnings name inputs outside the tested ranges.",
            width=79,
        ),
        epilog="models:\n"
        + "".join(f"  {k:<16} {d}\n" for k, (d, _) in MODELS.items())
        + "\nexample:\n  python -m replicate predict shots.csv --out predictions.csv "
        "--models forrestal,li_chen",
        **raw,
    )
    p.add_argument("shots", type=Path, help="CSV file of shots")
    p.add_argument("--out", help="CSV file to write (default: standard output)")
    models = ",".join(inspect.signature(predict).parameters["models"].default)
    p.add_argument("--models", default=models, help="comma-separated (default %(default)s)")
    p.add_argument(
        "--preset",
        choices=[*PRESETS, "none"],
        default="design",
        help="recommended_depth_mm: 'design', the deepest of the credible models (default)",
    )
    p = sub.add_parser(
        "data",
        help="list the data tables (rows, sources) or check them",
        description="List the tables of the data package with their row counts and sources, "
        "or check the whole package (Table Schema with frictionless, then plausibility and "
        "cross-table checks) with --check.",
    )
    p.add_argument("--check", action="store_true", help="validate; exit status 1 on any problem")
    p.add_argument("--data-dir", type=Path, metavar="DIR", help="default: the package's data")
    return parser


def main(argv: list[str] | None = None) -> int:
    """Run the command line on ``argv`` (default ``sys.argv[1:]``); return the exit status."""
    argv = sys.argv[1:] if argv is None else list(argv)
    debug = "--debug" in argv  # accepted anywhere on the line, not only before the subcommand
    try:
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always", RangeWarning)
            args = build_parser().parse_args([a for a in argv if a != "--debug"])
            if getattr(args, "out", None) is not None:  # before any run
                args.out = _writable(args.out)
            status = globals()[f"_{args.command}"](args)  # _simulate, _sweep, _predict, _data
        for w in caught:
            _say(w.message, "warning")
        return status
    except SystemExit as exc:
        return exc.code if isinstance(exc.code, int) else _say(str(exc.code))
    except MemoryError as exc:  # sizes (nodes, runs) this machine cannot hold
        return _say(
            f"not enough memory for the sizes asked for ({exc}); reduce --nodes or the runs"
        )
    except Exception as exc:  # one line instead of a traceback, unless --debug
        first = str(exc).splitlines()[0] if str(exc) else ""
        where = traceback.extract_tb(exc.__traceback__)[-1]  # the innermost frame
        ours = Path(where.filename).resolve().is_relative_to(_PACKAGE_DIR)  # an input check
        if isinstance(exc, (ValueError, TypeError)) and ours and not debug:
            return _say(first or type(exc).__name__)
        if debug:
            raise
        return _say(
            f"{type(exc).__name__} at {Path(where.filename).name}:{where.lineno}: {first} "
            "(rerun with --debug for the traceback)",
            kind="internal error",
        )
