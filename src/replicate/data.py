"""The project's data tables, loaded in SI units from the data package shipped with the package.

The data package is a Frictionless Data Package, ``datapackage.json`` and five tidy CSV tables
(one ``tabular-data-resource`` with a Table Schema each):

``shots``
    96 depth-of-penetration shots, copied verbatim from a secondary compilation in the units it
    publishes (mm, MPa, ...), with the project's columns ``shot_id``, ``set``, ``paper_case``,
    ``reference_key``, ``flags``, ``original_shot`` and ``original_table``.
``cases``
    The paper's cases 3 and 5 (projectile, target, forcing function, ``c0``), SI units.
``paper_constants``
    Constants stated in the paper (``c0``, ``p``, ``q``, ``A``, ``B``, ``C``, ``mu``), in SI and as printed.
``second_transcription``
    An independent transcription of 18 of the shots from the original articles' tables, verbatim,
    with the ``shots.csv`` row each matches.
``mass_loss``
    Per-shot relative mass loss against striking velocity. Empty: no source of these numbers could
    be reached. Rows are added only by :func:`replicate.digitize.import_wpd`.

Where the files live: inside the package, at ``replicate/datapackage`` (found with
:mod:`importlib.resources`, so an installed wheel carries them). In the repository that folder is
a symbolic link to the top-level ``data/``, the one copy that is edited and committed.

Jobs are split: this module loads (:func:`load`: SI DataFrames, column renames) and describes
(:func:`describe`, :func:`schema`); :mod:`replicate.datacheck` checks (the Table Schema by
``frictionless``, then what the standard cannot say: units the loader converts from, physical
plausibility, agreement between tables). :func:`validate` runs all checks.

:func:`load` is fast (about 10 ms for ``shots``; ``frictionless`` alone takes 0.2 s to import and
0.1 s per package check) and checks only what loading needs: readable UTF-8 without BOM or NUL
bytes, every row as long as the header, the header equal to the schema's fields, numbers that
parse, the unit of each numeric field the one the loader converts from. Constraints (ranges,
enums, patterns, keys) are checked by :func:`validate` (``python -m replicate data --check``, the
tests, and the book's data appendix). Every problem is a :class:`ValueError` whose message names
the file, the data row (1-based, header not counted) and its line, the column, the bad value and
what is allowed, e.g.::

    shots.csv row 12 (line 13), column striking_velocity_m_s: '-850': constraint error
    (constraint "minimum" is "0")
"""

from __future__ import annotations

import csv
import io
import json
import math
import os
import re
from importlib import resources
from pathlib import Path
from typing import Any

import pandas as pd

from . import _validate as check
from . import datacheck

__all__ = [
    "DATA_DIR",
    "DESCRIPTOR",
    "TABLES",
    "describe",
    "load",
    "read_descriptor",
    "resource",
    "schema",
    "validate",
]

#: The data package shipped inside the package (in the repository: a link to ``data/``).
DATA_DIR = Path(str(resources.files("replicate") / "datapackage"))
#: Name of the Data Package descriptor inside the data folder.
DESCRIPTOR = "datapackage.json"
#: The tables, in the order of the descriptor.
TABLES = ("shots", "cases", "paper_constants", "second_transcription", "mass_loss")

# For every numeric field of every table: (name once loaded, unit in the CSV, factor to SI).
# The descriptor's "unit" must be exactly the unit given here (a changed unit would silently
# change every loaded number), and the loader multiplies by the factor.
NUMERIC: dict[str, dict[str, tuple[str, str, float]]] = {
    "shots": {
        "paper_case": ("paper_case", "1", 1.0),
        "compilation_row": ("compilation_row", "1", 1.0),
        "projectile_uts_MPa": ("projectile_uts_Pa", "MPa", 1e6),
        "projectile_yield_MPa": ("projectile_yield_strength_Pa", "MPa", 1e6),
        "projectile_mass_kg": ("projectile_mass_kg", "kg", 1.0),
        "projectile_diameter_mm": ("projectile_diameter_m", "mm", 1e-3),
        "projectile_length_mm": ("projectile_length_m", "mm", 1e-3),
        "crh": ("crh", "1", 1.0),
        "projectile_density_kg_m3": ("projectile_density_kg_m3", "kg/m^3", 1.0),
        "target_density_kg_m3": ("target_density_kg_m3", "kg/m^3", 1.0),
        "target_fc_MPa": ("target_strength_Pa", "MPa", 1e6),
        "target_thickness_m": ("target_thickness_m", "m", 1.0),
        "target_face_area_m2": ("target_face_area_m2", "m^2", 1.0),
        "striking_velocity_m_s": ("striking_velocity_m_s", "m/s", 1.0),
        "penetration_depth_mm": ("depth_m", "mm", 1e-3),
    },
    "cases": {
        "case": ("case", "1", 1.0),
        "projectile_mass_kg": ("projectile_mass_kg", "kg", 1.0),
        "projectile_diameter_m": ("projectile_diameter_m", "m", 1.0),
        "projectile_length_m": ("projectile_length_m", "m", 1.0),
        "crh": ("crh", "1", 1.0),
        "projectile_density_kg_m3": ("projectile_density_kg_m3", "kg/m^3", 1.0),
        "projectile_yield_strength_Pa": ("projectile_yield_strength_Pa", "Pa", 1.0),
        "target_density_kg_m3": ("target_density_kg_m3", "kg/m^3", 1.0),
        "target_strength_Pa": ("target_strength_Pa", "Pa", 1.0),
        "mohs": ("mohs", "1", 1.0),
        "forcing_A_Pa": ("forcing_A_Pa", "Pa", 1.0),
        "forcing_B_Pa_s_m": ("forcing_B_Pa_s_m", "Pa s/m", 1.0),
        "forcing_C_kg_m3": ("forcing_C_kg_m3", "kg/m^3", 1.0),
        "c0_s2_m2": ("c0_s2_m2", "s^2/m^2", 1.0),
    },
    "paper_constants": {
        "value": ("value", "per row: see field unit", 1.0),
        "paper_value": ("paper_value", "per row: see field paper_unit", 1.0),
        "case": ("case", "1", 1.0),
    },
    "second_transcription": {
        "compilation_row": ("compilation_row", "1", 1.0),
        "target_fc_MPa": ("target_strength_Pa", "MPa", 1e6),
        "target_density_kg_m3": ("target_density_kg_m3", "kg/m^3", 1.0),
        "aggregate_max_mm": ("aggregate_max_m", "mm", 1e-3),
        "target_diameter_m": ("target_diameter_m", "m", 1.0),
        "target_length_m": ("target_length_m", "m", 1.0),
        "projectile_mass_kg": ("projectile_mass_kg", "kg", 1.0),
        "projectile_diameter_mm": ("projectile_diameter_m", "mm", 1e-3),
        "shank_length_mm": ("shank_length_m", "mm", 1e-3),
        "nose_length_mm": ("nose_length_m", "mm", 1e-3),
        "striking_velocity_m_s": ("striking_velocity_m_s", "m/s", 1.0),
        "residual_velocity_m_s": ("residual_velocity_m_s", "m/s", 1.0),
        "penetration_depth_m": ("depth_m", "m", 1.0),
    },
    "mass_loss": {
        "paper_case": ("paper_case", "1", 1.0),
        "striking_velocity_m_s": ("striking_velocity_m_s", "m/s", 1.0),
        "mass_loss": ("mass_loss", "1", 1.0),
        "input_line": ("input_line", "1", 1.0),
    },
}

_PROFILES = ("tabular-data-package", "tabular-data-resource")
_NUMBER = re.compile(r"[+-]?(?:[0-9]+\.?[0-9]*|\.[0-9]+)(?:[eE][+-]?[0-9]+)?")
_INTEGER = re.compile(r"[+-]?[0-9]+")

# Non-numeric columns renamed on loading.
_RENAME = {"shots": {"compilation_target_label": "target_label"}}

# Column order of the loaded shots table.
_SHOTS_ORDER = [
    "shot_id",
    "compilation_row",
    "set",
    "paper_case",
    "flags",
    "projectile_material",
    "projectile_uts_Pa",
    "projectile_yield_strength_Pa",
    "projectile_mass_kg",
    "projectile_diameter_m",
    "projectile_length_m",
    "crh",
    "projectile_density_kg_m3",
    "target_label",
    "target_density_kg_m3",
    "target_strength_Pa",
    "target_thickness_m",
    "target_face_area_m2",
    "striking_velocity_m_s",
    "depth_m",
    "cited_article",
    "reference_key",
    "compilation_author_label",
    "original_shot",
    "original_table",
]


def folder(data_dir: str | Path | None) -> Path:
    """The data folder ``data_dir`` as a Path (:data:`DATA_DIR` if None).

    Raises :class:`TypeError` if it is not a str or path, ``ValueError`` if it is no folder.
    """
    if data_dir is None:
        return DATA_DIR
    if not isinstance(data_dir, (str, os.PathLike)):
        raise check.InputTypeError(
            f"data_dir must be a folder path (str or Path), got {data_dir!r:.60}"
        )
    path = Path(data_dir)
    if not path.is_dir():
        raise ValueError(f"data_dir {str(path)!r} is not a folder")
    return path


def read_text(path: Path) -> str:
    """Read a file of the data package as UTF-8 text, refusing a BOM and NUL bytes.

    Parameters
    ----------
    path : Path
        The file.

    Returns
    -------
    str
        The text, line endings as in the file.

    Raises
    ------
    ValueError
        If the file is missing, not UTF-8, starts with a byte-order mark or holds a NUL byte
        (each named with the file and the line).
    """
    if not path.is_file():
        raise ValueError(f"{path.name}: file not found in {path.parent}")
    raw = path.read_bytes()
    if raw.startswith(b"\xef\xbb\xbf"):
        raise ValueError(
            f"{path.name} line 1: starts with a UTF-8 byte-order mark; save it without one"
        )
    if b"\x00" in raw:
        line = raw[: raw.index(b"\x00")].count(b"\n") + 1
        raise ValueError(f"{path.name} line {line}: holds a NUL byte (a binary or damaged file?)")
    try:
        return raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise ValueError(
            f"{path.name}: not valid UTF-8 text ({exc.reason} at byte {exc.start})"
        ) from None


def read_descriptor(data_dir: str | Path | None = None) -> dict:
    """Read ``datapackage.json`` and check what the loader relies on; return it as a dict.

    Parameters
    ----------
    data_dir : str or Path, optional
        Folder holding the descriptor and the CSV files; defaults to :data:`DATA_DIR`.

    Returns
    -------
    dict
        The parsed descriptor.

    Raises
    ------
    ValueError
        If the descriptor is missing, not valid JSON, lacks one of :data:`TABLES`, or gives a
        numeric field a unit other than the one the loader converts from.
    """
    text = read_text(folder(data_dir) / DESCRIPTOR)
    try:
        desc = json.loads(text)
    except json.JSONDecodeError as exc:
        raise ValueError(
            f"{DESCRIPTOR} line {exc.lineno}, column {exc.colno}: invalid JSON: {exc.msg}"
        ) from None
    _check_structure(desc)
    for res in desc["resources"]:
        for fld in res["schema"]["fields"]:
            _check_unit(res["name"], fld)
    return desc


def _check_structure(desc) -> None:
    """What the loader and frictionless rely on: the five resources, each a file of the folder
    with an inline schema. Nothing may point elsewhere: a path outside the folder, a URL or a
    profile, dialect or schema given by reference (frictionless would fetch or open it)."""
    # a malformed file, not a wrong argument: ValueError like every other data problem
    if not isinstance(desc, dict) or not isinstance(desc.get("resources"), list):
        raise ValueError(f"{DESCRIPTOR}: needs a JSON object with a list of 'resources'")  # noqa: TRY004
    if desc.get("profile", _PROFILES[0]) != _PROFILES[0]:
        raise ValueError(
            f"{DESCRIPTOR}: profile must be {_PROFILES[0]!r}, got {desc['profile']!r:.80}"
        )
    names = [r.get("name") if isinstance(r, dict) else None for r in desc["resources"]]
    if sorted(map(str, names)) != sorted(TABLES):
        raise ValueError(f"{DESCRIPTOR}: resources are {names}, expected exactly {list(TABLES)}")
    for res in desc["resources"]:
        where = f"{DESCRIPTOR} resource {res['name']}"
        path, sch = res.get("path"), res.get("schema")
        if not isinstance(path, str) or Path(path).name != path or path.startswith("."):
            raise ValueError(
                f"{where}: path must be the name of a file in the data folder, got {path!r:.80}"
            )
        if res.get("profile", _PROFILES[1]) != _PROFILES[1]:
            raise ValueError(
                f"{where}: profile must be {_PROFILES[1]!r}, got {res['profile']!r:.80}"
            )
        if not isinstance(res.get("dialect", {}), dict):
            raise ValueError(f"{where}: dialect must be an object, got {res['dialect']!r:.80}")  # noqa: TRY004
        fields = sch.get("fields") if isinstance(sch, dict) else None
        if not isinstance(fields, list) or not all(
            isinstance(f, dict) and isinstance(f.get("name"), str) for f in fields
        ):
            raise ValueError(
                f"{where}: schema must be an object with a list of named 'fields', got {sch!r:.80}"
            )


def _check_unit(table: str, fld: dict) -> None:
    where = f"{DESCRIPTOR} resource {table}, field {fld.get('name')}"
    expected = NUMERIC[table].get(fld.get("name"))
    if fld.get("type") in ("integer", "number"):
        if not isinstance(fld.get("unit"), str) or not fld["unit"].strip():
            raise ValueError(f"{where}: numeric field without a 'unit'")
        if expected is None:
            raise ValueError(f"{where}: numeric field unknown to replicate.data (no SI conversion)")
        if fld["unit"] != expected[1]:
            raise ValueError(
                f"{where}: unit {fld['unit']!r} is not the expected {expected[1]!r} "
                "(the loader converts from that unit)"
            )
    elif expected is not None:
        raise ValueError(f"{where}: type {fld.get('type')!r}, expected a numeric type")


def resource(desc: dict, name: str) -> dict:
    """The resource (table) ``name`` of a descriptor.

    Parameters
    ----------
    desc : dict
        As returned by :func:`read_descriptor`.
    name : str
        One of :data:`TABLES`.

    Returns
    -------
    dict
        The resource, with its ``schema``.

    Raises
    ------
    ValueError
        If ``name`` is not one of :data:`TABLES`.
    """
    if name not in TABLES:
        raise ValueError(f"unknown table {name!r} (tables: {', '.join(TABLES)})")
    return next(r for r in desc["resources"] if r["name"] == name)


def field(res: dict, name: str) -> dict:
    """The field ``name`` of a resource's schema (a dict with ``type``, ``constraints``, ...)."""
    return next(f for f in res["schema"]["fields"] if f["name"] == name)


def _read_csv(path: Path, res: dict) -> pd.DataFrame:
    """The table's cells as strings (``""`` for an empty cell), header checked against the schema."""
    text = read_text(path)
    names = [f["name"] for f in res["schema"]["fields"]]
    if not text.strip():
        raise ValueError(
            f"{path.name} line 1: the file is empty; expected the header {','.join(names)}"
        )
    reader = csv.reader(io.StringIO(text, newline=""), strict=True)
    try:
        records = list(reader)
    except csv.Error as exc:
        raise ValueError(f"{path.name} line {reader.line_num}: malformed CSV ({exc})") from None
    header, body = records[0], records[1:]
    for row, cells in enumerate(body, 1):
        if len(cells) != len(header):
            raise ValueError(
                f"{path.name} row {row} (line {row + 1}): {len(cells)} cells, the header "
                f"{len(header)} (a blank line, or a missing or extra comma?)"
            )
    for col in names:
        if col not in header:
            raise ValueError(
                f"{path.name} line 1 (header), column {col}: the column is missing "
                f"(expected columns, in order: {','.join(names)})"
            )
    if len(header) > len(names):
        raise ValueError(
            f"{path.name} line 1 (header), column {header[len(names)]}: column "
            f"{len(names) + 1} is not in the schema (expected columns, in order: {','.join(names)})"
        )
    if header != names:
        k = next(i for i, (a, b) in enumerate(zip(header, names)) if a != b)
        raise ValueError(
            f"{path.name} line 1 (header), column {header[k]}: column {k + 1} is {header[k]!r}, "
            f"expected {names[k]!r} (expected columns, in order: {','.join(names)})"
        )
    return pd.DataFrame(body, columns=header, dtype=str)


def load(name: str, data_dir: str | Path | None = None) -> pd.DataFrame:
    """Load one table in SI units.

    Parameters
    ----------
    name : {"shots", "cases", "paper_constants", "second_transcription", "mass_loss"}
        The table (the file stem of its CSV).
    data_dir : str or Path, optional
        Folder with ``datapackage.json`` and the CSV files; defaults to :data:`DATA_DIR`.

    Returns
    -------
    pandas.DataFrame
        One row per data row of the CSV. Lengths in m, stresses in Pa, masses in kg, densities in
        kg/m^3, velocities in m/s, areas in m^2, ``c0`` in s^2/m^2; the unit is the suffix of the
        column name. Numbers are ``float64``, required integers ``int64``, optional integers
        nullable ``Int64``, strings ``str`` with ``""`` for an empty cell. For ``shots`` the
        columns are ``shot_id, compilation_row, set, paper_case, flags`` (``;``-separated, ``""``
        if none), ``projectile_material, projectile_uts_Pa, projectile_yield_strength_Pa,
        projectile_mass_kg, projectile_diameter_m, projectile_length_m, crh,
        projectile_density_kg_m3, target_label, target_density_kg_m3, target_strength_Pa,
        target_thickness_m, target_face_area_m2, striking_velocity_m_s, depth_m, cited_article,
        reference_key, compilation_author_label, original_shot, original_table``.

    Raises
    ------
    ValueError
        If the name is unknown, or the descriptor or the table cannot be loaded (one-line
        message naming the file, row, line, column, value and what is allowed). Constraints
        are checked by :func:`validate`, not here.

    Examples
    --------
    >>> shots = load("shots")
    >>> case3 = shots[shots.paper_case == 3]
    """
    ddir = folder(data_dir)
    res = resource(read_descriptor(ddir), name)
    raw = _read_csv(ddir / res["path"], res)
    out: dict[str, pd.Series] = {}
    for fld in res["schema"]["fields"]:
        col = raw[fld["name"]]
        if fld["type"] in ("integer", "number"):
            si_name, _, factor = NUMERIC[name][fld["name"]]
            out[si_name] = _numbers(col, fld, res["path"], factor)
        else:
            out[_RENAME.get(name, {}).get(fld["name"], fld["name"])] = col.astype(str)
    frame = pd.DataFrame(out)
    return frame[_SHOTS_ORDER] if name == "shots" else frame


def _numbers(col: pd.Series, fld: dict, fname: str, factor: float) -> pd.Series:
    """Parse a numeric column with Python's correctly rounded ``float``; name the first bad cell."""
    integer = fld["type"] == "integer"
    pattern = _INTEGER if integer else _NUMBER
    values = []
    for row, cell in enumerate(col, 1):
        if cell == "":
            values.append(None)
            continue
        value = float(cell) if pattern.fullmatch(cell) else math.nan
        if not math.isfinite(value):
            kind = "an integer" if integer else "a finite number"
            raise ValueError(
                f"{fname} row {row} (line {row + 1}), column {fld['name']}: {cell!r} is not {kind}"
            )
        values.append(int(cell) if integer else value * factor)
    if integer:
        required = fld.get("constraints", {}).get("required", False)
        dtype = "int64" if required and None not in values else "Int64"
        return pd.Series([pd.NA if v is None else v for v in values], dtype=dtype)
    return pd.Series([math.nan if v is None else v for v in values], dtype="float64")


def validate(data_dir: str | Path | None = None) -> dict[str, int]:
    """Check the data package completely: Table Schema, then the project's own checks.

    First ``frictionless`` validates the descriptor and every table against its Table Schema
    (types, required cells, ranges, enums, patterns, unique and primary keys), reporting every
    error. Then :mod:`replicate.datacheck` checks what the standard cannot say: the units the
    loader converts from, the sources, the flag vocabulary, physical plausibility (velocity not 0
    nor in km/s, depths in mm not in m, a projectile longer than its nose, no repeated rows), and
    the agreement between tables. The project's checks run on a package that passes the schema
    (their tables must load).

    Parameters
    ----------
    data_dir : str or Path, optional
        Folder to check; defaults to :data:`DATA_DIR`.

    Returns
    -------
    dict of str to int
        Number of data rows of each table.

    Raises
    ------
    ValueError
        Listing every problem found, one line each, naming file, row, line and column; the first
        line is the first problem.
    """
    ddir = folder(data_dir)
    desc = read_descriptor(ddir)
    for name in TABLES:
        read_text(ddir / resource(desc, name)["path"])
    problems = datacheck.schema_problems(desc, ddir)
    if not problems:
        tables = {n: load(n, ddir) for n in TABLES}
        problems = datacheck.project_problems(desc, tables)
    if problems:
        raise ValueError("\n".join(problems))
    return {n: len(t) for n, t in tables.items()}


def _fmt(value: Any) -> str:
    return format(value, ".12g") if isinstance(value, float) else str(value)


def _source_text(src: dict) -> str:
    extra = [f"{k} {src[k]}" for k in ("commit", "sha256") if k in src]
    return src["title"] + (f" ({', '.join(extra)})" if extra else "")


def describe(data_dir: str | Path | None = None) -> pd.DataFrame:
    """Tidy overview of the tables, for the book's data appendix (validates first).

    Parameters
    ----------
    data_dir : str or Path, optional
        Folder to describe; defaults to :data:`DATA_DIR`.

    Returns
    -------
    pandas.DataFrame
        One row per table with columns ``name``, ``path``, ``title``, ``rows`` (data rows),
        ``columns`` (number of columns in the CSV), ``description`` and ``sources`` (titles
        joined by ``" | "``, with commit and sha256 where the descriptor gives them).
    """
    ddir = folder(data_dir)
    counts = validate(ddir)
    desc = read_descriptor(ddir)
    rows = []
    for n in TABLES:
        res = resource(desc, n)
        sources = " | ".join(_source_text(s) for s in res["sources"])
        rows.append(
            {
                "name": n,
                "path": res["path"],
                "title": res.get("title", ""),
                "rows": counts[n],
                "columns": len(res["schema"]["fields"]),
                "description": res.get("description", ""),
                "sources": sources,
            }
        )
    return pd.DataFrame(rows)


def schema(name: str, data_dir: str | Path | None = None) -> pd.DataFrame:
    """Field list of one table with units, for the book's data appendix.

    Parameters
    ----------
    name : str
        One of :data:`TABLES`.
    data_dir : str or Path, optional
        Folder with ``datapackage.json``; defaults to :data:`DATA_DIR`.

    Returns
    -------
    pandas.DataFrame
        One row per CSV column: ``field`` (name in the CSV), ``loaded_as`` (name in the DataFrame
        of :func:`load`), ``type``, ``unit`` (in the CSV), ``loaded_unit`` (SI), ``required``,
        ``constraints`` (text) and ``description``.
    """
    res = resource(read_descriptor(data_dir), name)
    si_of = {"mm": "m", "MPa": "Pa"}
    rows = []
    for fld in res["schema"]["fields"]:
        n = fld["name"]
        cons = dict(fld.get("constraints", {}))
        required = bool(cons.pop("required", False))
        text = []
        for k, v in cons.items():
            if k == "enum":
                v = (
                    ", ".join(map(_fmt, v))
                    if len(v) <= 6
                    else f"{len(v)} values (see datapackage.json)"
                )
                text.append(f"one of {v}")
            elif k == "unique":
                text.append("unique")
            elif k == "pattern" and "vocabulary" in fld:
                continue  # the pattern only restates the vocabulary listed below
            else:
                text.append(f"{k} {_fmt(v)}")
        if "vocabulary" in fld:
            text.append("tags: " + ", ".join(v["value"] for v in fld["vocabulary"]))
        unit = fld.get("unit", "")
        loaded = NUMERIC[name][n][0] if n in NUMERIC[name] else _RENAME.get(name, {}).get(n, n)
        rows.append(
            {
                "field": n,
                "loaded_as": loaded,
                "type": fld["type"],
                "unit": unit,
                "loaded_unit": si_of.get(unit, unit),
                "required": required,
                "constraints": "; ".join(text),
                "description": fld.get("description", ""),
            }
        )
    return pd.DataFrame(rows)
