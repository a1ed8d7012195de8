"""Import WebPlotDigitizer exports of mass-loss plots into the data package's ``mass_loss.csv``.

The per-shot mass loss of the paper's Figs. 1, 2 and 4 (refs. [6], [7], [13]) is in no reachable
source, so ``data/mass_loss.csv`` ships with no rows. Rows are added only by digitizing a
calibrated plot of dm/m0 against Vs (or Vs^2) with WebPlotDigitizer and importing its CSV export
here, which records where every point came from (``source``, ``digitized_from``, the file name
and sha256, the line, the raw x and y and their units).

An import cannot lose rows: it holds an exclusive lock (``fcntl.flock`` on :data:`LOCK_NAME` in
the data folder) from reading the package to replacing ``mass_loss.csv``, so a concurrent import
waits and then sees the first one's rows. Under the lock the new rows are appended to a copy of
the package in a temporary folder, the copy is validated (:func:`replicate.data.validate`), and
only then is ``mass_loss.csv`` replaced atomically (a temporary file renamed over it). The
temporary folder is removed on every exit; one left by a killed run (its name holds the process
id) is removed by the next import. A point is refused if its set, or the same file, holds one
within :data:`TOLERANCE` in both striking velocity and mass loss, whatever the file's line
endings, header or units.

Project tooling, not part of the package. Example::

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

_NUMBER_RE = re.compile(r"[+-]?(?:[0-9]+\.?[0-9]*|\.[0-9]+)(?:[eE][+-]?[0-9]+)?")
_NONFINITE = {"nan", "inf", "infinity"}


def _path(name: str, value) -> Path:
    if not isinstance(value, (str, os.PathLike)):
        raise check.InputTypeError(f"{name} must be a file path (str or Path), got {value!r:.60}")
    return Path(value)


def read_wpd(path: str | Path) -> list[tuple[int, str, str, float, float]]:
    """Read a WebPlotDigitizer CSV export.

    Accepted: at most :data:`MAX_INPUT_BYTES` of UTF-8 text (a byte-order mark is skipped: a
    foreign export, unlike the package's own files), LF or CRLF line endings, ``x,y`` per line,
    with no header or WebPlotDigitizer's (``X,Y``, optionally after a line naming the data set).
    Blank lines are ignored.

    Parameters
    ----------
    path : str or Path
        The exported file.

    Returns
    -------
    list of (int, str, str, float, float)
        For every point: line number in the file, x and y as written (stripped), x and y as
        numbers (in the plot's units).

    Raises
    ------
    ValueError
        If the file does not exist, is a directory, is larger than :data:`MAX_INPUT_BYTES`, is
        empty, not UTF-8, holds a NUL byte, has a line without exactly two cells, a
        non-numeric, non-finite or negative cell, or no data line.
    """
    path = _path("path", path)
    if path.is_dir():
        raise ValueError(f"{path}: is a directory (expected a WebPlotDigitizer CSV export)")
    if not path.is_file():
        raise ValueError(f"{path}: no such file (expected a WebPlotDigitizer CSV export)")
    if path.stat().st_size > MAX_INPUT_BYTES:
        raise ValueError(
            f"{path}: {path.stat().st_size:,} bytes, more than the {MAX_INPUT_BYTES:,} a "
            "WebPlotDigitizer export of one plot needs (not an export?)"
        )
    raw = path.read_bytes()
    if b"\x00" in raw:
        raise ValueError(f"{path}: holds a NUL byte; expected a text export 'x,y' per line")
    try:
        text = raw.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        raise ValueError(f"{path}: not UTF-8 text ({exc.reason} at byte {exc.start})") from None
    lines = [
        (k, [c.strip() for c in cells])
        for k, cells in enumerate(csv.reader(text.splitlines()), 1)
        if any(c.strip() for c in cells)
    ]
    if not lines:
        raise ValueError(
            f"{path} line 1: the file is empty (expected lines 'x,y' from WebPlotDigitizer)"
        )

    def is_xy(k: int) -> bool:
        return len(lines) > k and [c.lower() for c in lines[k][1]] == ["x", "y"]

    # WebPlotDigitizer's header: "X,Y", or a data-set name line (not numbers) followed by "X,Y".
    first = lines[0][1]
    if is_xy(0):
        lines = lines[1:]
    elif len(first) <= 2 and not all(_NUMBER_RE.fullmatch(c) for c in first) and is_xy(1):
        lines = lines[2:]
    if not lines:
        raise ValueError(f"{path}: no data line after the header (expected lines 'x,y')")
    points = []
    for line, cells in lines:
        if len(cells) != 2:
            raise ValueError(f"{path} line {line}: {len(cells)} columns, expected 2 (x, y)")
        values = []
        for col, cell in zip(("1 (x)", "2 (y)"), cells):
            where = f"{path} line {line}, column {col}"
            finite = bool(_NUMBER_RE.fullmatch(cell)) and math.isfinite(float(cell))
            if not finite and (
                cell.lower().lstrip("+-") in _NONFINITE or _NUMBER_RE.fullmatch(cell)
            ):
                raise ValueError(f"{where}: {cell!r} is not a finite number")
            if not finite:
                raise ValueError(f"{where}: {cell!r} is not a number")
            v = float(cell)
            if v < 0:
                raise ValueError(
                    f"{where}: {cell} is negative; velocities and mass losses cannot be "
                    "(re-digitize the point)"
                )
            values.append(v)
        points.append((line, cells[0], cells[1], values[0], values[1]))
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
    """Refuse points that the set already holds, or that the file gives twice (:data:`TOLERANCE`)."""
    old = existing[existing["set"] == set_name]
    old = list(zip(old.index + 1, zip(old["striking_velocity_m_s"], old["mass_loss"])))
    found, inside = [], []
    for k, (line, point) in enumerate(new):
        row = next((i for i, p in old if _same(point, p)), None)
        if row is not None:
            found.append(f"line {line} = mass_loss.csv row {row}")
        twin = next((ln for ln, p in new[:k] if _same(point, p)), None)
        if twin is not None:
            inside.append(f"line {line} = line {twin}")
    if inside:
        raise ValueError(
            f"{path}: {len(inside)} points repeat an earlier point of the file (same velocity "
            f"and mass loss within {TOLERANCE:.0e}): " + ", ".join(inside)
        )
    if found:
        raise ValueError(
            f"{path}: {len(found)} of {len(new)} points are already in mass_loss.csv for set "
            f"{set_name!r} (same velocity and mass loss within {TOLERANCE:.0e}): "
            + ", ".join(found)
        )


@contextlib.contextmanager
def _locked(ddir: Path):
    """Hold an exclusive lock on the data folder: ``flock`` on :data:`LOCK_NAME` inside it."""
    try:
        fh = open(ddir / LOCK_NAME, "a")  # noqa: SIM115 (closed below, after the yield)
    except OSError as exc:
        raise ValueError(
            f"cannot lock {ddir / LOCK_NAME} ({exc.strerror}); import into a writable copy of "
            "the data folder with --data-dir"
        ) from None
    with fh:
        fcntl.flock(fh, fcntl.LOCK_EX)  # released when the file is closed, or the process dies
        yield


def _remove_stale(ddir: Path, table: str) -> None:
    """Remove what a killed import left: its temporary table (only a lock holder writes one) and
    its trial folders (named with the process id, removed once that process is gone)."""
    for tmp in ddir.glob(f".{table}.*.tmp"):
        tmp.unlink(missing_ok=True)
    for folder in Path(tempfile.gettempdir()).glob(f"{_TMP_PREFIX}*-*"):
        pid = folder.name[len(_TMP_PREFIX) :].split("-", 1)[0]
        try:
            os.kill(int(pid), 0)
        except ProcessLookupError:
            shutil.rmtree(folder, ignore_errors=True)
        except (ValueError, OSError):  # not ours, or another user's process (alive)
            continue


def _write_atomically(target: Path, text: str) -> None:
    fd, tmp = tempfile.mkstemp(prefix=f".{target.name}.", suffix=".tmp", dir=target.parent)
    try:
        with os.fdopen(fd, "w", encoding="utf-8", newline="") as fh:
            fh.write(text)
        shutil.copymode(target, tmp)
        os.replace(tmp, target)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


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
    """Import a WebPlotDigitizer export of dm/m0 against Vs or Vs^2 into ``mass_loss.csv``.

    Parameters
    ----------
    path : str or Path
        WebPlotDigitizer CSV export (see :func:`read_wpd`).
    set_name : str
        The set of ``shots.csv`` the points belong to (e.g. ``"forrestal1996_62.8MPa_0.478kg"``).
    source : str
        One line of text: where the numbers were digitized from (figure, article, who, which tool).
    x : {"velocity", "velocity_squared"}
        What the plot's x axis is: striking velocity Vs or Vs^2.
    x_unit : str
        Unit of x: ``"m/s"`` or ``"km/s"`` for velocity, ``"m^2/s^2"`` or ``"km^2/s^2"`` for
        velocity_squared.
    y_unit : {"fraction", "percent"}
        Unit of the mass loss dm/m0 on the y axis.
    paper_case : int, optional
        The paper's case (3 or 5); defaults to the set's ``paper_case`` and must agree with it.
    reference_key : str, optional
        BibTeX key of the tests' article; defaults to the set's ``reference_key``.
    data_dir : str or Path, optional
        Data folder to append to; defaults to the package's data (:data:`replicate.data.DATA_DIR`).
    dry_run : bool
        Check and return the rows without writing anything (and without taking the lock).
    figure : str, optional
        Figure the points were digitized from (column ``digitized_from``), e.g. ``"paper Fig. 4(a)"``.

    Returns
    -------
    pandas.DataFrame
        The new rows as :func:`replicate.data.load` returns them (velocity in m/s, mass loss
        as a fraction).

    Raises
    ------
    TypeError
        If ``path``, ``data_dir``, ``source``, ``figure`` or ``paper_case`` is not of the type
        given above.
    ValueError
        On malformed input (see :func:`read_wpd`), an unknown set, quantity or unit, a mass loss
        above 1, a velocity beyond the schema's range, a case or key that contradicts the set,
        points the set already holds or the file repeats (see :data:`TOLERANCE`), or any problem
        that :func:`replicate.data.validate` finds in the data package with the new rows.
        Nothing is written then.
    """
    path = _path("path", path)
    ddir = data.folder(data_dir)
    source, figure = _text(path, "source", source, True), _text(path, "figure", figure, False)
    if x not in X_UNITS:
        raise ValueError(f"{path}: unknown x quantity {x!r} (allowed: {', '.join(X_UNITS)})")
    if x_unit not in X_UNITS[x]:
        raise ValueError(
            f"{path}: unknown unit {x_unit!r} for x = {x} (allowed: {', '.join(X_UNITS[x])})"
        )
    if y_unit not in Y_UNITS:
        raise ValueError(f"{path}: unknown y unit {y_unit!r} (allowed: {', '.join(Y_UNITS)})")
    if paper_case is not None and (isinstance(paper_case, bool) or not isinstance(paper_case, int)):
        raise check.InputTypeError(f"paper_case must be an integer or None, got {paper_case!r:.60}")
    points = read_wpd(path)
    digest = hashlib.sha256(path.read_bytes()).hexdigest()
    with contextlib.nullcontext() if dry_run else _locked(ddir):
        desc = data.read_descriptor(ddir)
        res = data.resource(desc, "mass_loss")
        target = ddir / res["path"]
        if not dry_run and not (os.access(target, os.W_OK) and os.access(ddir, os.W_OK)):
            raise ValueError(
                f"{path}: cannot write {target} (permission denied); import into a writable "
                "copy of the data folder with --data-dir"
            )
        if not dry_run:
            _remove_stale(ddir, target.name)
        rows = _rows(path, ddir, res, points, digest, set_name, source, figure, x, x_unit,
                     y_unit, paper_case, reference_key)  # fmt: skip
        text = data.read_text(target)
        buffer = io.StringIO()
        csv.writer(buffer, lineterminator="\n").writerows(rows)
        text += ("\n" if text and not text.endswith("\n") else "") + buffer.getvalue()
        with tempfile.TemporaryDirectory(prefix=f"{_TMP_PREFIX}{os.getpid()}-") as tmp:
            trial = Path(tmp)
            for name in data.TABLES:
                shutil.copy2(ddir / data.resource(desc, name)["path"], trial)
            shutil.copy2(ddir / data.DESCRIPTOR, trial)
            (trial / target.name).write_text(text, encoding="utf-8", newline="")
            try:
                data.validate(trial)
            except ValueError as exc:
                raise ValueError(
                    f"{path}: the data package with the new rows is not valid, nothing written: "
                    f"{str(exc).splitlines()[0]}"
                ) from None
            frame = data.load("mass_loss", trial).tail(len(rows)).reset_index(drop=True)
        if not dry_run:
            _write_atomically(target, text)
    return frame


def _rows(path, ddir, res, points, digest, set_name, source, figure, x, x_unit, y_unit, paper_case,
          reference_key) -> list[list[str]]:  # fmt: skip
    """The new rows of ``mass_loss.csv``, checked against the set and the table (under the lock)."""
    known_sets = data.field(res, "set")["constraints"]["enum"]
    if set_name not in known_sets:
        raise ValueError(f"{path}: unknown set {set_name!r} (known sets: {', '.join(known_sets)})")
    shots = data.load("shots", ddir)
    of_set = shots[shots["set"] == set_name]
    if of_set.empty:
        raise ValueError(f"{path}: set {set_name!r} has no shots in shots.csv")
    set_case = None if pd.isna(of_set["paper_case"].iloc[0]) else int(of_set["paper_case"].iloc[0])
    if paper_case is None:
        paper_case = set_case
    elif paper_case != set_case:
        raise ValueError(
            f"{path}: case {paper_case} contradicts set {set_name!r}, whose shots have "
            f"paper_case {'empty' if set_case is None else set_case}"
        )
    keys = data.field(res, "reference_key")["constraints"]["enum"]
    if reference_key is None:
        reference_key = str(of_set["reference_key"].iloc[0])
    elif reference_key not in keys:
        raise ValueError(
            f"{path}: unknown reference key {reference_key!r} (allowed: {', '.join(keys)})"
        )
    vmax = data.field(res, "striking_velocity_m_s")["constraints"].get("maximum", math.inf)
    rows, new = [], []
    for line, raw_x, raw_y, xv, yv in points:
        velocity, loss = X_UNITS[x][x_unit](xv), yv * Y_UNITS[y_unit]
        if loss > 1:
            hint = " (wrong --y-unit? use percent)" if y_unit == "fraction" else ""
            raise ValueError(
                f"{path} line {line}, column 2 (y): mass loss {raw_y} {y_unit} is above 1 "
                f"(100 %){hint}"
            )
        if velocity > vmax:
            raise ValueError(
                f"{path} line {line}, column 1 (x): {raw_x} {x_unit} gives a velocity of "
                f"{velocity:.6g} m/s, above the maximum {vmax:g} m/s (wrong --x or --x-unit?)"
            )
        new.append((line, (velocity, loss)))
        rows.append(
            [f"{set_name}/{digest[:12]}/{line}", set_name, "" if paper_case is None else str(paper_case),
             repr(velocity), repr(loss), reference_key, source, "digitized", figure, path.name,
             digest, str(line), raw_x, x, x_unit, raw_y, y_unit]
        )  # fmt: skip
    _duplicates(path, set_name, new, data.load("mass_loss", ddir))
    return rows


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
    path, dry_run = args.pop("file"), args["dry_run"]
    try:
        rows = import_wpd(path, **args)
    except (ValueError, TypeError) as exc:
        print(f"digitize: error: {str(exc).splitlines()[0]}", file=sys.stderr)
        return 2
    for r in rows.itertuples(index=False):
        print(f"  line {r.input_line}: Vs = {r.striking_velocity_m_s:.6g} m/s, "
              f"dm/m0 = {r.mass_loss:.6g}")  # fmt: skip
    target = Path(args["data_dir"] or data.DATA_DIR) / "mass_loss.csv"
    if dry_run:
        print(f"dry run: {len(rows)} rows from {path} are valid; {target} not changed")
    else:
        print(f"appended {len(rows)} rows from {path} (set {args['set_name']}) to {target}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
