"""Import WebPlotDigitizer exports of mass-loss plots into ``data/mass_loss.csv``.

The per-shot mass loss of the paper's Figs. 1, 2 and 4 (refs. [6], [7], [13]) is not available in
any reachable source, so ``data/mass_loss.csv`` ships with its schema and no rows. The only way
to add rows is to digitize a calibrated plot of relative mass loss dm/m0 against striking
velocity Vs (or Vs^2) with WebPlotDigitizer, export the points as CSV and import them here, which
records for every point where it came from (``source``, ``digitized_from``, the file name, its
sha256, the line, the raw x and y as written and their units).

Accepted input: comma-separated text, UTF-8, two columns ``x,y`` per line, either without a header
or with WebPlotDigitizer's header (a line ``X,Y``, optionally preceded by a line with the data
set's name). Blank lines are ignored. Anything else is refused with a one-line ``ValueError``
naming the file, the line and the problem.

Example (command line)::

    replicate digitize fig4a.csv --set forrestal1996_62.8MPa_0.478kg \\
        --source "paper Fig. 4(a), digitized with WebPlotDigitizer 4.6 by J. Doe" \\
        --figure "paper Fig. 4(a)" --x velocity --x-unit m/s --y-unit percent --dry-run
"""

from __future__ import annotations

import argparse
import csv
import hashlib
import math
import re
from pathlib import Path

import pandas as pd

from . import data as _data

__all__ = ["X_UNITS", "Y_UNITS", "read_wpd", "import_wpd", "register_cli"]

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
        If the file is empty, not UTF-8, has a line without exactly two cells, a non-numeric,
        non-finite or negative cell, or no data line.
    """
    path = Path(path)
    try:
        text = path.read_bytes().decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        raise ValueError(f"{path}: not UTF-8 text ({exc.reason} at byte {exc.start})") from None
    lines = [(k, cells) for k, cells in enumerate(csv.reader(text.splitlines()), 1)
             if any(c.strip() for c in cells)]
    if not lines:
        raise ValueError(f"{path} line 1: the file is empty (expected lines 'x,y' from WebPlotDigitizer)")

    def is_xy(cells):
        return [c.strip().lower() for c in cells] == ["x", "y"]

    def numeric(cell):
        return bool(_NUMBER_RE.fullmatch(cell.strip())) or cell.strip().lower() in _NONFINITE

    # WebPlotDigitizer's header: "X,Y", or a data-set name line followed by "X,Y".
    first_line, first = lines[0]
    if is_xy(first):
        lines = lines[1:]
    elif not all(numeric(c) for c in first) and len(lines) > 1 and is_xy(lines[1][1]) and len(first) <= 2:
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
                raise ValueError(f"{path} line {line}, column {col}: {raw!r} is not a finite number")
            if not _NUMBER_RE.fullmatch(raw):
                raise ValueError(f"{path} line {line}, column {col}: {raw!r} is not a number")
            v = float(raw)
            if not math.isfinite(v):
                raise ValueError(f"{path} line {line}, column {col}: {raw!r} is not a finite number")
            if v < 0:
                raise ValueError(f"{path} line {line}, column {col}: {raw} is negative; velocities and "
                                 "mass losses cannot be (re-digitize the point)")
            values.append(v)
        points.append((line, cells[0].strip(), cells[1].strip(), values[0], values[1]))
    return points


def _field(resource: dict, name: str) -> dict:
    return next(f for f in resource["schema"]["fields"] if f["name"] == name)


def import_wpd(path: str | Path, set_name: str, source: str, x: str = "velocity", x_unit: str = "m/s",
               y_unit: str = "fraction", paper_case: int | None = None, reference_key: str | None = None,
               data_dir: str | Path | None = None, dry_run: bool = False,
               figure: str | None = None) -> pd.DataFrame:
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
        Data folder to append to; defaults to the project's ``data/``.
    dry_run : bool
        Check and return the rows without writing anything.
    figure : str, optional
        Figure the points were digitized from (column ``digitized_from``), e.g. ``"paper Fig. 4(a)"``.

    Returns
    -------
    pandas.DataFrame
        The new rows as :func:`replicate.data.load` would return them (velocity in m/s, mass loss
        as a fraction).

    Raises
    ------
    ValueError
        On malformed input (see :func:`read_wpd`), an unknown set, quantity or unit, a mass loss
        above 1, a velocity beyond the schema's range, a case or key that contradicts the set, a
        file already imported for the set, or any schema violation of the new rows.
    """
    path = Path(path)
    ddir = _data._dir(data_dir)
    desc = _data.read_descriptor(ddir)
    res = _data._resource(desc, "mass_loss")

    if x not in X_UNITS:
        raise ValueError(f"{path}: unknown x quantity {x!r} (allowed: {', '.join(X_UNITS)})")
    if x_unit not in X_UNITS[x]:
        raise ValueError(f"{path}: unknown unit {x_unit!r} for x = {x} (allowed: {', '.join(X_UNITS[x])})")
    if y_unit not in Y_UNITS:
        raise ValueError(f"{path}: unknown y unit {y_unit!r} (allowed: {', '.join(Y_UNITS)})")
    if not isinstance(source, str) or not source.strip() or "\n" in source or "\r" in source:
        raise ValueError(f"{path}: source must be one non-empty line of text saying where the numbers "
                         "were digitized from")
    source = source.strip()
    figure = (figure or "").strip()
    if "\n" in figure or "\r" in figure:
        raise ValueError(f"{path}: figure must be one line of text")
    known_sets = _field(res, "set")["constraints"]["enum"]
    if set_name not in known_sets:
        raise ValueError(f"{path}: unknown set {set_name!r} (known sets: {', '.join(known_sets)})")

    shots = _data.load("shots", ddir)
    of_set = shots[shots["set"] == set_name]
    if of_set.empty:
        raise ValueError(f"{path}: set {set_name!r} has no shots in shots.csv")
    set_case = of_set["paper_case"].iloc[0]
    set_case = None if pd.isna(set_case) else int(set_case)
    if paper_case is None:
        paper_case = set_case
    elif paper_case != set_case:
        raise ValueError(f"{path}: case {paper_case} contradicts set {set_name!r}, whose shots have "
                         f"paper_case {'empty' if set_case is None else set_case}")
    keys = _field(res, "reference_key")["constraints"]["enum"]
    if reference_key is None:
        reference_key = str(of_set["reference_key"].iloc[0])
    elif reference_key not in keys:
        raise ValueError(f"{path}: unknown reference key {reference_key!r} (allowed: {', '.join(keys)})")

    points = read_wpd(path)
    digest = hashlib.sha256(path.read_bytes()).hexdigest()
    vmax = _field(res, "striking_velocity_m_s")["constraints"].get("maximum", math.inf)
    new = []
    for line, raw_x, raw_y, xv, yv in points:
        velocity = X_UNITS[x][x_unit](xv)
        loss = yv * Y_UNITS[y_unit]
        if loss > 1:
            raise ValueError(f"{path} line {line}, column 2 (y): mass loss {raw_y} {y_unit} is above 1 "
                             f"(100 %){' (wrong --y-unit? use percent)' if y_unit == 'fraction' else ''}")
        if velocity > vmax:
            raise ValueError(f"{path} line {line}, column 1 (x): {raw_x} {x_unit} gives a velocity of "
                             f"{velocity:.6g} m/s, above the maximum {vmax:g} m/s (wrong --x or --x-unit?)")
        new.append([f"{set_name}/{digest[:12]}/{line}", set_name, "" if paper_case is None else str(paper_case),
                    repr(velocity), repr(loss), reference_key, source, "digitized", figure, path.name, digest,
                    str(line), raw_x, x, x_unit, raw_y, y_unit])

    target = ddir / res["path"]
    records = _data._read_csv(target)
    existing = _data.check_rows(res, records, res["path"])
    again = [k + 1 for k, (s, h) in enumerate(zip(existing["set"], existing["input_sha256"]))
             if s == set_name and h == digest]
    if again:
        raise ValueError(f"{path}: this file (sha256 {digest[:12]}...) is already imported for set "
                         f"{set_name!r} (mass_loss.csv rows {', '.join(map(str, again))})")
    last = records[-1][0] if records else 1
    extra = [(last + k, row) for k, row in enumerate(new, 1)]
    columns = _data.check_rows(res, records + extra, res["path"])
    frame = _data.to_frame("mass_loss", res, {n: v[len(records) - 1:] for n, v in columns.items()})
    if not dry_run:
        text = target.read_text(encoding="utf-8")
        with target.open("a", encoding="utf-8", newline="") as fh:
            if text and not text.endswith("\n"):
                fh.write("\n")
            csv.writer(fh, lineterminator="\n").writerows(new)
        _data.validate(ddir)
    return frame.reset_index(drop=True)


def _cli(args: argparse.Namespace) -> int:
    rows = import_wpd(args.file, args.set_name, args.source, x=args.x, x_unit=args.x_unit,
                      y_unit=args.y_unit, paper_case=args.paper_case, reference_key=args.reference_key,
                      data_dir=args.data_dir, dry_run=args.dry_run, figure=args.figure)
    for r in rows.itertuples(index=False):
        print(f"  line {r.input_line}: Vs = {r.striking_velocity_m_s:.6g} m/s, dm/m0 = {r.mass_loss:.6g}")
    target = _data._dir(args.data_dir) / "mass_loss.csv"
    if args.dry_run:
        print(f"dry run: {len(rows)} rows from {args.file} are valid; {target} not changed")
    else:
        print(f"appended {len(rows)} rows from {args.file} (set {args.set_name}) to {target}")
    return 0


def register_cli(subparsers) -> argparse.ArgumentParser:
    """Add the ``digitize`` subcommand to an ``argparse`` subparsers object.

    ``replicate digitize FILE --set NAME --source "..." [--x velocity|velocity_squared]
    [--x-unit U] [--y-unit fraction|percent] [--case N] [--reference-key KEY] [--figure F]
    [--dry-run] [--data-dir DIR]`` imports a WebPlotDigitizer export into ``mass_loss.csv``.

    Parameters
    ----------
    subparsers : argparse._SubParsersAction
        As returned by ``ArgumentParser.add_subparsers()``.

    Returns
    -------
    argparse.ArgumentParser
        The new subparser; its handler (``set_defaults(func=...)``) returns the exit status and
        raises ``ValueError`` on bad input.
    """
    units = sorted({u for d in X_UNITS.values() for u in d})
    p = subparsers.add_parser(
        "digitize", help="import a WebPlotDigitizer CSV of dm/m0 against Vs into data/mass_loss.csv",
        description="Import a WebPlotDigitizer CSV export (two columns x, y) of a calibrated plot of the "
                    "relative mass loss dm/m0 against the striking velocity Vs or Vs^2 into "
                    "data/mass_loss.csv, with its provenance.")
    p.add_argument("file", type=Path, help="the WebPlotDigitizer CSV export")
    p.add_argument("--set", dest="set_name", required=True, metavar="NAME", help="set of shots.csv")
    p.add_argument("--source", required=True, help="where the numbers were digitized from (free text)")
    p.add_argument("--x", choices=list(X_UNITS), default="velocity", help="x axis quantity (default velocity)")
    p.add_argument("--x-unit", choices=units, default="m/s", help="unit of x (default m/s)")
    p.add_argument("--y-unit", choices=list(Y_UNITS), default="fraction", help="unit of dm/m0 (default fraction)")
    p.add_argument("--case", dest="paper_case", type=int, default=None, metavar="N",
                   help="the paper's case (default: the set's)")
    p.add_argument("--reference-key", default=None, metavar="KEY", help="BibTeX key (default: the set's)")
    p.add_argument("--figure", default=None, help="figure digitized, e.g. 'paper Fig. 4(a)'")
    p.add_argument("--dry-run", action="store_true", help="check only, write nothing")
    p.add_argument("--data-dir", type=Path, default=None, metavar="DIR", help="data folder (default: data/)")
    p.set_defaults(func=_cli)
    return p
