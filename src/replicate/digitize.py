"""Import WebPlotDigitizer exports of mass-loss plots into the data package's ``mass_loss.csv``.

The per-shot mass loss of the paper's Figs. 1, 2 and 4 (refs. [6], [7], [13]) is not available in
any reachable source, so ``data/mass_loss.csv`` ships with its schema and no rows. The only way
to add rows is to digitize a calibrated plot of relative mass loss dm/m0 against striking
velocity Vs (or Vs^2) with WebPlotDigitizer, export the points as CSV and import them here, which
records for every point where it came from (``source``, ``digitized_from``, the file name, its
sha256, the line, the raw x and y as written and their units).

Accepted input: comma-separated text, UTF-8 (a byte-order mark is skipped: this is a foreign
export, unlike the data package's own files, which must have none), LF or CRLF line endings, two
columns ``x,y`` per line, either without a header or with WebPlotDigitizer's header (a line
``X,Y``, optionally preceded by a line with the data set's name). Blank lines are ignored.
Anything else is refused with a one-line ``ValueError`` naming the file, the line and the problem.

An import checks everything before it writes: the new rows are appended to a copy of the data
package in a temporary folder and the whole copy is validated (:func:`replicate.data.validate`);
only then is ``mass_loss.csv`` replaced, atomically (a temporary file renamed over it). A failed
import leaves the table as it was. Points already in the table are refused by content, not by
file: a point is a duplicate if the set holds a point within :data:`TOLERANCE` of it in both
striking velocity and mass loss, whatever the file's line endings, header or units.

Example (command line)::

    replicate digitize fig4a.csv --set forrestal1996_62.8MPa_0.478kg \\
        --source "paper Fig. 4(a), digitized with WebPlotDigitizer 4.6 by J. Doe" \\
        --figure "paper Fig. 4(a)" --x velocity --x-unit m/s --y-unit percent --dry-run
"""

from __future__ import annotations

import csv
import hashlib
import io
import math
import os
import re
import shutil
import tempfile
from pathlib import Path

import pandas as pd

from . import data

__all__ = ["TOLERANCE", "X_UNITS", "Y_UNITS", "import_wpd", "read_wpd"]

#: Two points of a set are the same point if velocity and mass loss agree within this relative
#: tolerance (mass losses near 0 within a tenth of it, absolute): far below what a digitizer
#: resolves on a plot, far above the rounding of a unit conversion (percent, Vs^2, km/s).
TOLERANCE = 1e-3

#: Digitized x quantity -> {unit: function giving the striking velocity in m/s}.
X_UNITS = {
    "velocity": {"m/s": lambda v: v, "km/s": lambda v: v * 1e3},
    "velocity_squared": {"m^2/s^2": math.sqrt, "km^2/s^2": lambda v: math.sqrt(v) * 1e3},
}
#: Digitized y unit -> factor giving dm/m0 as a fraction.
Y_UNITS = {"fraction": 1.0, "percent": 0.01}

_NUMBER_RE = re.compile(r"[+-]?(?:[0-9]+\.?[0-9]*|\.[0-9]+)(?:[eE][+-]?[0-9]+)?")
_NONFINITE = {"nan", "+nan", "-nan", "inf", "+inf", "-inf", "infinity", "+infinity", "-infinity"}


def read_wpd(path: str | Path) -> list[tuple[int, str, str, float, float]]:
    """Read a WebPlotDigitizer CSV export.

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
        If the file does not exist, is empty, not UTF-8, holds a NUL byte, has a line without
        exactly two cells, a non-numeric, non-finite or negative cell, or no data line.
    """
    path = Path(path)
    if not path.is_file():
        raise ValueError(f"{path}: no such file (expected a WebPlotDigitizer CSV export)")
    raw = path.read_bytes()
    if b"\x00" in raw:
        raise ValueError(f"{path}: holds a NUL byte; expected a text export 'x,y' per line")
    try:
        text = raw.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        raise ValueError(f"{path}: not UTF-8 text ({exc.reason} at byte {exc.start})") from None
    lines = [
        (k, cells)
        for k, cells in enumerate(csv.reader(text.splitlines()), 1)
        if any(c.strip() for c in cells)
    ]
    if not lines:
        raise ValueError(
            f"{path} line 1: the file is empty (expected lines 'x,y' from WebPlotDigitizer)"
        )

    def is_xy(cells: list[str]) -> bool:
        return [c.strip().lower() for c in cells] == ["x", "y"]

    def numeric(cell: str) -> bool:
        return bool(_NUMBER_RE.fullmatch(cell.strip())) or cell.strip().lower() in _NONFINITE

    # WebPlotDigitizer's header: "X,Y", or a data-set name line followed by "X,Y".
    first = lines[0][1]
    if is_xy(first):
        lines = lines[1:]
    elif (
        not all(numeric(c) for c in first)
        and len(lines) > 1
        and is_xy(lines[1][1])
        and len(first) <= 2
    ):
        lines = lines[2:]
    if not lines:
        raise ValueError(f"{path}: no data line after the header (expected lines 'x,y')")

    points = []
    for line, cells in lines:
        if len(cells) != 2:
            raise ValueError(f"{path} line {line}: {len(cells)} columns, expected 2 (x, y)")
        values = []
        for col, cell in zip(("1 (x)", "2 (y)"), cells):
            raw = cell.strip()
            if raw.lower() in _NONFINITE:
                raise ValueError(
                    f"{path} line {line}, column {col}: {raw!r} is not a finite number"
                )
            if not _NUMBER_RE.fullmatch(raw):
                raise ValueError(f"{path} line {line}, column {col}: {raw!r} is not a number")
            v = float(raw)
            if not math.isfinite(v):
                raise ValueError(
                    f"{path} line {line}, column {col}: {raw!r} is not a finite number"
                )
            if v < 0:
                raise ValueError(
                    f"{path} line {line}, column {col}: {raw} is negative; velocities and "
                    "mass losses cannot be (re-digitize the point)"
                )
            values.append(v)
        points.append((line, cells[0].strip(), cells[1].strip(), values[0], values[1]))
    return points


def _check_arguments(
    path: Path, x: str, x_unit: str, y_unit: str, source: str, figure: str
) -> None:
    if x not in X_UNITS:
        raise ValueError(f"{path}: unknown x quantity {x!r} (allowed: {', '.join(X_UNITS)})")
    if x_unit not in X_UNITS[x]:
        raise ValueError(
            f"{path}: unknown unit {x_unit!r} for x = {x} (allowed: {', '.join(X_UNITS[x])})"
        )
    if y_unit not in Y_UNITS:
        raise ValueError(f"{path}: unknown y unit {y_unit!r} (allowed: {', '.join(Y_UNITS)})")
    if not isinstance(source, str) or not source.strip() or "\n" in source or "\r" in source:
        raise ValueError(
            f"{path}: source must be one non-empty line of text saying where the numbers "
            "were digitized from"
        )
    if "\n" in figure or "\r" in figure:
        raise ValueError(f"{path}: figure must be one line of text")


def _duplicates(path: Path, new: list[list[str]], existing: pd.DataFrame) -> None:
    """Refuse points that the set already holds (same velocity and mass loss within TOLERANCE)."""
    found = []
    for row in new:
        v, loss, line = float(row[3]), float(row[4]), row[11]
        same = [
            k + 1
            for k, (s, ve, le) in enumerate(
                zip(existing["set"], existing["striking_velocity_m_s"], existing["mass_loss"])
            )
            if s == row[1]
            and math.isclose(v, ve, rel_tol=TOLERANCE)
            and math.isclose(loss, le, rel_tol=TOLERANCE, abs_tol=TOLERANCE * 1e-1)
        ]
        if same:
            found.append(f"line {line} = mass_loss.csv row {same[0]}")
    if found:
        raise ValueError(
            f"{path}: {len(found)} of {len(new)} points are already in mass_loss.csv for set "
            f"{new[0][1]!r} (same velocity and mass loss within {TOLERANCE:.0e}): "
            + ", ".join(found)
        )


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
        Free text: where the numbers were digitized from (figure, article, who, which tool).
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
        Check and return the rows without writing anything.
    figure : str, optional
        Figure the points were digitized from (column ``digitized_from``), e.g. ``"paper Fig. 4(a)"``.

    Returns
    -------
    pandas.DataFrame
        The new rows as :func:`replicate.data.load` returns them (velocity in m/s, mass loss
        as a fraction).

    Raises
    ------
    ValueError
        On malformed input (see :func:`read_wpd`), an unknown set, quantity or unit, a mass loss
        above 1, a velocity beyond the schema's range, a case or key that contradicts the set,
        points the set already holds (see :data:`TOLERANCE`), or any problem that
        :func:`replicate.data.validate` finds in the data package with the new rows. Nothing
        is written then.
    """
    path = Path(path)
    ddir = Path(data_dir) if data_dir is not None else data.DATA_DIR
    figure = (figure or "").strip()
    _check_arguments(path, x, x_unit, y_unit, source, figure)
    source = source.strip()
    desc = data.read_descriptor(ddir)
    res = data.resource(desc, "mass_loss")
    known_sets = data.field(res, "set")["constraints"]["enum"]
    if set_name not in known_sets:
        raise ValueError(f"{path}: unknown set {set_name!r} (known sets: {', '.join(known_sets)})")

    shots = data.load("shots", ddir)
    of_set = shots[shots["set"] == set_name]
    if of_set.empty:
        raise ValueError(f"{path}: set {set_name!r} has no shots in shots.csv")
    set_case = of_set["paper_case"].iloc[0]
    set_case = None if pd.isna(set_case) else int(set_case)
    if paper_case is None:
        paper_case = set_case
    elif paper_case != set_case:
        shown = "empty" if set_case is None else set_case
        raise ValueError(
            f"{path}: case {paper_case} contradicts set {set_name!r}, whose shots have "
            f"paper_case {shown}"
        )
    keys = data.field(res, "reference_key")["constraints"]["enum"]
    if reference_key is None:
        reference_key = str(of_set["reference_key"].iloc[0])
    elif reference_key not in keys:
        raise ValueError(
            f"{path}: unknown reference key {reference_key!r} (allowed: {', '.join(keys)})"
        )

    points = read_wpd(path)
    digest = hashlib.sha256(path.read_bytes()).hexdigest()
    vmax = data.field(res, "striking_velocity_m_s")["constraints"].get("maximum", math.inf)
    new = []
    for line, raw_x, raw_y, xv, yv in points:
        velocity = X_UNITS[x][x_unit](xv)
        loss = yv * Y_UNITS[y_unit]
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
        case_text = "" if paper_case is None else str(paper_case)
        new.append(
            [f"{set_name}/{digest[:12]}/{line}", set_name, case_text, repr(velocity), repr(loss),
             reference_key, source, "digitized", figure, path.name, digest, str(line), raw_x, x,
             x_unit, raw_y, y_unit]
        )  # fmt: skip
    _duplicates(path, new, data.load("mass_loss", ddir))

    target = ddir / res["path"]
    if not dry_run and not (os.access(target, os.W_OK) and os.access(ddir, os.W_OK)):
        raise ValueError(
            f"{path}: cannot write {target} (permission denied); import into a writable copy "
            "of the data folder with --data-dir"
        )
    text = data.read_text(target)
    if text and not text.endswith("\n"):
        text += "\n"
    buffer = io.StringIO()
    csv.writer(buffer, lineterminator="\n").writerows(new)
    text += buffer.getvalue()
    with tempfile.TemporaryDirectory(prefix="replicate-digitize-") as tmp:
        trial = Path(tmp)
        for name in data.TABLES:
            shutil.copy2(ddir / data.resource(desc, name)["path"], trial)
        shutil.copy2(ddir / data.DESCRIPTOR, trial)
        (trial / res["path"]).write_text(text, encoding="utf-8", newline="")
        try:
            data.validate(trial)
        except ValueError as exc:
            raise ValueError(
                f"{path}: the data package with the new rows is not valid, nothing written: "
                f"{str(exc).splitlines()[0]}"
            ) from None
        frame = data.load("mass_loss", trial).tail(len(new)).reset_index(drop=True)
    if not dry_run:
        _write_atomically(target, text)
    return frame
