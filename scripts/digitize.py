"""Import WebPlotDigitizer exports of mass-loss plots into the data package's ``mass_loss.csv``.

The per-shot mass loss of the paper's Figs. 1, 2 and 4 (refs. [6], [7], [13]) is in no reachable
source, so ``data/mass_loss.csv`` ships with no rows. Rows are added only by importing here the
CSV export of a calibrated plot of dm/m0 against Vs (or Vs^2), digitized with WebPlotDigitizer;
every point keeps where it came from (``source``, ``digitized_from``, the file's name and
sha256, the line, the raw x and y and their units). An import holds a lock on the data folder
from reading the package to replacing ``mass_loss.csv`` (a concurrent import waits and then
sees the first one's rows), validates the package with the new rows in a temporary copy, and
replaces the table atomically. Project tooling, not part of the package. Example::

    python scripts/digitize.py fig4a.csv --set forrestal1996_62.8MPa_0.478kg \\
        --source "paper Fig. 4(a), digitized with WebPlotDigitizer 4.6 by J. Doe" \\
        --figure "paper Fig. 4(a)" --x velocity --x-unit m/s --y-unit percent --dry-run

Exit status 0, or 2 with one line ``digitize: error: ...`` on bad input.
"""

from __future__ import annotations

import argparse
import contextlib
import csv
import fcntl
import hashlib
import io
import math
import os
import re
import shutil
import sys
import tempfile
from pathlib import Path

import pandas as pd

from replicate import _validate as check
from replicate import data

#: Two points of a set are the same point if velocity and mass loss agree within this relative
#: tolerance (mass losses near 0 within a tenth of it, absolute): far below what a digitizer
#: resolves on a plot, far above the rounding of a unit conversion (percent, Vs^2, km/s).
TOLERANCE = 1e-3
#: Largest input accepted, in bytes: a digitized plot has at most a few thousand points
#: (about 20 bytes a line); 1 MB holds 50,000 and is read in milliseconds.
MAX_INPUT_BYTES = 1_000_000
#: Lock file in the data folder, held for the whole read-validate-write of an import.
LOCK_NAME = ".replicate-digitize.lock"
_TMP_PREFIX = "replicate-digitize-"
#: Digitized x quantity -> {unit: function giving the striking velocity in m/s}.
X_UNITS = {
    "velocity": {"m/s": lambda v: v, "km/s": lambda v: v * 1e3},
    "velocity_squared": {"m^2/s^2": math.sqrt, "km^2/s^2": lambda v: math.sqrt(v) * 1e3},
}
#: Digitized y unit -> factor giving dm/m0 as a fraction.
Y_UNITS = {"fraction": 1.0, "percent": 0.01}
# a decimal number, or nan and inf in any case (read, then refused as not finite)
_NUMBER = re.compile(
    r"[+-]?([0-9]+\.?[0-9]*|\.[0-9]+)([eE][+-]?[0-9]+)?|[+-]?(?i:nan|inf|infinity)"
)


def read_wpd(path: Path) -> list[tuple[int, str, str, float, float]]:
    """A WebPlotDigitizer CSV export as (line, x and y as written, x and y in the plot's units).

    At most :data:`MAX_INPUT_BYTES` of UTF-8 text (a byte-order mark is skipped: a foreign
    export, unlike the package's own files), LF or CRLF, ``x,y`` per line, with no header or
    WebPlotDigitizer's (``X,Y``, optionally after a line naming the data set); blank lines are
    ignored. ``ValueError`` for anything else, or a cell that is no finite number >= 0.
    """
    if not path.is_file():
        wrong = "is a directory" if path.is_dir() else "no such file"
        raise ValueError(f"{path}: {wrong} (expected a WebPlotDigitizer CSV export)")
    if path.stat().st_size > MAX_INPUT_BYTES:
        raise ValueError(
            f"{path}: {path.stat().st_size:,} bytes, more than the {MAX_INPUT_BYTES:,} a "
            "WebPlotDigitizer export of one plot needs (not an export?)"
        )
    text = data.read_text(path, bom=True)
    lines = [
        (k, [c.strip() for c in cells])
        for k, cells in enumerate(csv.reader(text.splitlines()), 1)
        if any(c.strip() for c in cells)
    ]
    if not lines:
        raise ValueError(
            f"{path} line 1: the file is empty (expected lines 'x,y' from WebPlotDigitizer)"
        )
    # WebPlotDigitizer's header: "X,Y", or a data-set name line (not numbers) followed by "X,Y".
    xy = [k for k, (_, cells) in enumerate(lines[:2]) if [c.lower() for c in cells] == ["x", "y"]]
    named = len(lines[0][1]) <= 2 and not all(_NUMBER.fullmatch(c) for c in lines[0][1])
    if xy[:1] == [0] or (xy == [1] and named):
        lines = lines[xy[0] + 1 :]
    if not lines:
        raise ValueError(f"{path}: no data line after the header (expected lines 'x,y')")
    points = []
    for line, cells in lines:
        if len(cells) != 2:
            raise ValueError(f"{path} line {line}: {len(cells)} columns, expected 2 (x, y)")
        for col, cell in zip(("1 (x)", "2 (y)"), cells):
            where = f"{path} line {line}, column {col}"
            if not _NUMBER.fullmatch(cell):
                raise ValueError(f"{where}: {cell!r} is not a number")
            if not math.isfinite(float(cell)):
                raise ValueError(f"{where}: {cell!r} is not a finite number")
            if float(cell) < 0:
                raise ValueError(
                    f"{where}: {cell} is negative; velocities and mass losses cannot be "
                    "(re-digitize the point)"
                )
        points.append((line, *cells, float(cells[0]), float(cells[1])))
    return points


def _text(path: Path, name: str, value, required: bool) -> str:
    if value is None and not required:
        return ""
    if not isinstance(value, str):
        raise check.InputTypeError(f"{name} must be one line of text, got {value!r:.60}")
    if "\n" in value or "\r" in value or (required and not value.strip()):
        raise ValueError(
            f"{path}: {name} must be one {'non-empty ' * required}line of text"
            + (" saying where the numbers were digitized from" if name == "source" else "")
        )
    return value.strip()


def _same(a: tuple[float, float], b: tuple[float, float]) -> bool:
    return math.isclose(a[0], b[0], rel_tol=TOLERANCE) and math.isclose(
        a[1], b[1], rel_tol=TOLERANCE, abs_tol=TOLERANCE * 1e-1
    )


def _duplicates(path: Path, set_name: str, new: list[tuple], existing: pd.DataFrame) -> None:
    """Refuse points the set already holds or the file gives twice (:data:`TOLERANCE`)."""
    old = existing[existing["set"] == set_name]
    old = list(zip(old.index + 1, zip(old["striking_velocity_m_s"], old["mass_loss"])))
    found, inside = [], []
    for k, (line, point) in enumerate(new):
        found += [f"line {line} = mass_loss.csv row {i}" for i, p in old if _same(point, p)][:1]
        inside += [f"line {line} = line {ln}" for ln, p in new[:k] if _same(point, p)][:1]
    same = f"(same velocity and mass loss within {TOLERANCE:.0e}): "
    if inside:
        raise ValueError(
            f"{path}: {len(inside)} points repeat an earlier point of the file {same}"
            + ", ".join(inside)
        )
    if found:
        raise ValueError(
            f"{path}: {len(found)} of {len(new)} points are already in mass_loss.csv for set "
            f"{set_name!r} {same}" + ", ".join(found)
        )


def import_wpd(
    path: str | Path,
    set_name: str,
    source: str,
    x: str = "velocity",
    x_unit: str = "m/s",
    y_unit: str = "fraction",
    paper_case: int | None = None,
    reference_key: str | None = None,
    data_dir: str | Path | None = None,
    dry_run: bool = False,
    figure: str | None = None,
) -> pd.DataFrame:
    """Import a WebPlotDigitizer export (:func:`read_wpd`) of dm/m0 against Vs or Vs^2 into
    ``mass_loss.csv``; returns the new rows as :func:`replicate.data.load` gives them.

    ``set_name`` is a set of ``shots.csv``; ``source`` one line saying where the numbers were
    digitized from (figure, article, who, which tool); ``x``, ``x_unit`` the plot's x axis and its
    unit (:data:`X_UNITS`), ``y_unit`` that of dm/m0 (:data:`Y_UNITS`); ``paper_case`` and
    ``reference_key`` default to the set's; ``figure`` fills ``digitized_from``. ``dry_run``
    checks without writing or locking.

    ``TypeError`` for an argument of the wrong type; ``ValueError`` for malformed input, an
    unknown set, quantity or unit, a point repeated (:data:`TOLERANCE`), or any problem
    :func:`replicate.data.validate` finds with the new rows (naming the point's input line).
    Nothing is written then.
    """
    if not isinstance(path, (str, os.PathLike)):
        raise check.InputTypeError(f"path must be a file path (str or Path), got {path!r:.60}")
    path, ddir = Path(path), data.folder(data_dir)
    source, figure = _text(path, "source", source, True), _text(path, "figure", figure, False)
    check.choice("x", x, tuple(X_UNITS))
    check.choice("x_unit", x_unit, tuple(X_UNITS[x]))
    check.choice("y_unit", y_unit, tuple(Y_UNITS))
    if paper_case is not None:
        check.integer("paper_case", paper_case, ge=1)
    points = read_wpd(path)
    digest = hashlib.sha256(path.read_bytes()).hexdigest()
    with contextlib.ExitStack() as lock:
        if not dry_run:  # the lock (flock, released when closed or the process dies)
            try:
                fcntl.flock(lock.enter_context(open(ddir / LOCK_NAME, "a")), fcntl.LOCK_EX)
            except OSError as exc:
                raise ValueError(
                    f"cannot lock {ddir / LOCK_NAME} ({exc.strerror}); import into a writable "
                    "copy of the data folder with --data-dir"
                ) from None
        desc = data.read_descriptor(ddir)
        target = ddir / data.resource(desc, "mass_loss")["path"]
        if not dry_run:
            if not (os.access(target, os.W_OK) and os.access(ddir, os.W_OK)):
                raise ValueError(
                    f"{path}: cannot write {target} (permission denied); import into a writable "
                    "copy of the data folder with --data-dir"
                )
            # what a killed import left: its temporary table (only a lock holder writes one) and
            # its trial folders (named with its process id: removed once that process is gone)
            for part in ddir.glob(f".{target.name}.*.tmp"):
                part.unlink(missing_ok=True)
            for folder in Path(tempfile.gettempdir()).glob(f"{_TMP_PREFIX}*-*"):
                try:
                    os.kill(int(folder.name[len(_TMP_PREFIX) :].split("-", 1)[0]), 0)
                except ProcessLookupError:
                    shutil.rmtree(folder, ignore_errors=True)
                except (ValueError, OSError):  # not ours, or another user's process (alive)
                    continue
        shots, old = data.load("shots", ddir), data.load("mass_loss", ddir)
        of_set = shots[shots["set"] == set_name]
        if of_set.empty:
            known = ", ".join(sorted(shots["set"].unique()))
            raise ValueError(f"{path}: unknown set {set_name!r} (known sets: {known})")
        if paper_case is None and not pd.isna(of_set["paper_case"].iloc[0]):
            paper_case = int(of_set["paper_case"].iloc[0])
        if reference_key is None:
            reference_key = str(of_set["reference_key"].iloc[0])
        buffer, new = io.StringIO(), []
        for line, raw_x, raw_y, xv, yv in points:
            velocity, loss = X_UNITS[x][x_unit](xv), yv * Y_UNITS[y_unit]
            new.append((line, (velocity, loss)))
            csv.writer(buffer, lineterminator="\n").writerow(
                [f"{set_name}/{digest[:12]}/{line}", set_name, paper_case, repr(velocity),
                 repr(loss), reference_key, source, "digitized", figure, path.name, digest, line,
                 raw_x, x, x_unit, raw_y, y_unit]
            )  # fmt: skip
        _duplicates(path, set_name, new, old)
        text = data.read_text(target)
        text += ("\n" if text and not text.endswith("\n") else "") + buffer.getvalue()
        with tempfile.TemporaryDirectory(prefix=f"{_TMP_PREFIX}{os.getpid()}-") as tmp:
            for name in (*(data.resource(desc, n)["path"] for n in data.TABLES), data.DESCRIPTOR):
                shutil.copy2(ddir / name, tmp)
            (Path(tmp) / target.name).write_text(text, encoding="utf-8", newline="")
            try:
                data.validate(tmp)
            except ValueError as exc:
                first = str(exc).splitlines()[0]
                row = re.match(rf"{target.name} row (\d+) ", first)
                k = int(row[1]) - len(old) - 1 if row else -1
                raise ValueError(
                    f"{path}: the data package with the new rows is not valid, nothing written: "
                    f"{first}"
                    + (f" (the point of line {points[k][0]})" if 0 <= k < len(points) else "")
                ) from None
            frame = data.load("mass_loss", tmp).tail(len(new)).reset_index(drop=True)
        if not dry_run:  # atomic: a temporary file renamed over the table
            fd, part = tempfile.mkstemp(prefix=f".{target.name}.", suffix=".tmp", dir=ddir)
            try:
                with os.fdopen(fd, "w", encoding="utf-8", newline="") as fh:
                    fh.write(text)
                shutil.copymode(target, part)
                os.replace(part, target)
            except BaseException:
                Path(part).unlink(missing_ok=True)
                raise
    return frame


def main(argv: list[str] | None = None) -> int:
    """The command line (module docstring); returns the exit status."""
    p = argparse.ArgumentParser(
        prog="python scripts/digitize.py",
        description="Import a WebPlotDigitizer CSV export (x, y) of dm/m0 against Vs or Vs^2 "
        "into the data package's mass_loss.csv, with its provenance (import_wpd).",
    )
    p.add_argument("file", type=Path, help="the WebPlotDigitizer CSV export")
    p.add_argument("--set", dest="set_name", required=True, metavar="NAME", help="set of shots.csv")
    p.add_argument("--source", required=True, help="where the numbers were digitized from")
    p.add_argument("--x", choices=list(X_UNITS), default="velocity", help="x axis quantity")
    units = sorted({u for d in X_UNITS.values() for u in d})
    p.add_argument("--x-unit", choices=units, default="m/s", help="unit of x (default m/s)")
    p.add_argument("--y-unit", choices=list(Y_UNITS), default="fraction", help="unit of dm/m0")
    p.add_argument("--case", dest="paper_case", type=int, metavar="N", help="default: the set's")
    p.add_argument("--reference-key", metavar="KEY", help="BibTeX key (default: the set's)")
    p.add_argument("--figure", help="figure digitized, e.g. 'paper Fig. 4(a)'")
    p.add_argument("--dry-run", action="store_true", help="check only, write nothing")
    p.add_argument("--data-dir", type=Path, metavar="DIR", help="default: the package's data")
    args = vars(p.parse_args(argv))
    path = args.pop("file")
    try:
        rows = import_wpd(path, **args)
    except (ValueError, TypeError) as exc:
        print(f"digitize: error: {str(exc).splitlines()[0]}", file=sys.stderr)
        return 2
    for r in rows.itertuples(index=False):
        print(f"  line {r.input_line}: Vs = {r.striking_velocity_m_s:.6g} m/s, "
              f"dm/m0 = {r.mass_loss:.6g}")  # fmt: skip
    target = Path(args["data_dir"] or data.DATA_DIR) / "mass_loss.csv"
    if args["dry_run"]:
        print(f"dry run: {len(rows)} rows from {path} are valid; {target} not changed")
    else:
        print(f"appended {len(rows)} rows from {path} (set {args['set_name']}) to {target}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
