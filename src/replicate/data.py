"""The project's data tables: loading in SI units, validation against ``data/datapackage.json``.

The folder ``data/`` holds four tidy CSV tables described by a Frictionless Data Package
(``data/datapackage.json``, one ``tabular-data-resource`` with a Table Schema per table):

``shots``
    96 depth-of-penetration shots, copied verbatim from a secondary compilation in the units it
    publishes (mm, MPa, ...), with the project's columns ``shot_id``, ``set``, ``paper_case``,
    ``reference_key`` and ``flags``.
``cases``
    The paper's cases 3 and 5 (projectile, target, forcing function, ``c0``), SI units.
``paper_constants``
    Constants stated in the paper (``c0``, ``p``, ``q``, ``A``, ``B``, ``C``, ``mu``), in SI and as printed.
``mass_loss``
    Per-shot relative mass loss against striking velocity. Empty: no source of these numbers could
    be reached. Rows are added only by :func:`replicate.digitize.import_wpd`.

:func:`load` returns a table as a :class:`pandas.DataFrame` in SI units with SI-suffixed column
names (``projectile_diameter_mm`` in the CSV becomes ``projectile_diameter_m`` in metres,
``target_fc_MPa`` becomes ``target_strength_Pa`` in pascals, ...). Every load first validates the
table against its Table Schema with a small validator written here (types ``integer``, ``number``,
``string``; constraints ``required``, ``minimum``, ``maximum``, ``enum``, ``pattern``, ``unique``;
``primaryKey``; the exact columns in their order; sources and units in the descriptor). Every
problem raises :class:`ValueError` with a one-line message naming the file, the data row (1-based,
header not counted) and its line in the file, the column, the bad value and what is allowed, e.g.::

    shots.csv row 12 (line 13), column striking_velocity_m_s: -850 is below the minimum 0
"""

from __future__ import annotations

import argparse
import csv
import json
import math
import re
from pathlib import Path
from typing import Any

import pandas as pd

__all__ = ["DATA_DIR", "TABLES", "load", "validate", "describe", "schema", "register_cli"]

#: The project's data folder, found relative to the package (``<repository>/data``).
DATA_DIR = Path(__file__).resolve().parents[2] / "data"
#: Name of the Data Package descriptor inside the data folder.
DESCRIPTOR = "datapackage.json"
#: The tables, in the order of the descriptor.
TABLES = ("shots", "cases", "paper_constants", "mass_loss")

_TYPES = ("integer", "number", "string")
_NUMBER_RE = re.compile(r"[+-]?(?:[0-9]+\.?[0-9]*|\.[0-9]+)(?:[eE][+-]?[0-9]+)?")
_INTEGER_RE = re.compile(r"[+-]?[0-9]+")
_HEX40 = re.compile(r"[0-9a-f]{40}")
_HEX64 = re.compile(r"[0-9a-f]{64}")

# For every numeric field of every table: (name once loaded, unit in the CSV, factor to SI).
# The descriptor's "unit" must be exactly the unit given here (a changed unit would silently
# change every loaded number), and the loader multiplies by the factor.
_NUMERIC: dict[str, dict[str, tuple[str, str, float]]] = {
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
    "mass_loss": {
        "paper_case": ("paper_case", "1", 1.0),
        "striking_velocity_m_s": ("striking_velocity_m_s", "m/s", 1.0),
        "mass_loss": ("mass_loss", "1", 1.0),
        "input_line": ("input_line", "1", 1.0),
    },
}

# Non-numeric columns renamed on loading.
_RENAME = {"shots": {"compilation_target_label": "target_label"}}

# Column order of the loaded shots table.
_SHOTS_ORDER = [
    "shot_id", "compilation_row", "set", "paper_case", "flags", "projectile_material",
    "projectile_uts_Pa", "projectile_yield_strength_Pa", "projectile_mass_kg",
    "projectile_diameter_m", "projectile_length_m", "crh", "projectile_density_kg_m3",
    "target_label", "target_density_kg_m3", "target_strength_Pa", "target_thickness_m",
    "target_face_area_m2", "striking_velocity_m_s", "depth_m", "cited_article", "reference_key",
    "compilation_author_label",
]

# paper_constants: unit as printed -> (SI unit, factor); checks value == paper_value * factor.
_PAPER_UNITS = {
    "MPa": ("Pa", 1e6),
    "s^2/km^2": ("s^2/m^2", 1e-6),
    "kg/m^3": ("kg/m^3", 1.0),
    "1": ("1", 1.0),
}


# --------------------------------------------------------------------------------------------
# descriptor


def _dir(data_dir: str | Path | None) -> Path:
    return DATA_DIR if data_dir is None else Path(data_dir)


def _fmt(value: Any) -> str:
    """Format a bound or a typed value for a message (``0``, ``3000``, ``1e-06``)."""
    if isinstance(value, float):
        return format(value, ".12g")
    return str(value)


def read_descriptor(data_dir: str | Path | None = None) -> dict:
    """Read and check ``datapackage.json``; return it as a dict.

    Parameters
    ----------
    data_dir : str or Path, optional
        Folder holding the descriptor and the CSV files; defaults to the project's ``data/``.

    Returns
    -------
    dict
        The parsed descriptor.

    Raises
    ------
    ValueError
        If the descriptor is missing, not valid JSON, or breaks a rule of the project's Table
        Schema subset (profile, resources, fields, types, units, primary keys, sources).
    """
    path = _dir(data_dir) / DESCRIPTOR
    if not path.is_file():
        raise ValueError(f"{DESCRIPTOR}: file not found in {path.parent}")
    try:
        desc = json.loads(path.read_text(encoding="utf-8"))
    except UnicodeDecodeError as exc:
        raise ValueError(f"{DESCRIPTOR}: not valid UTF-8 text ({exc.reason} at byte {exc.start})") from None
    except json.JSONDecodeError as exc:
        raise ValueError(f"{DESCRIPTOR} line {exc.lineno}, column {exc.colno}: invalid JSON: {exc.msg}") from None
    if not isinstance(desc, dict):
        raise ValueError(f"{DESCRIPTOR}: the top level must be a JSON object")
    if desc.get("profile") != "tabular-data-package":
        raise ValueError(f"{DESCRIPTOR}: profile is {desc.get('profile')!r}, expected 'tabular-data-package'")
    resources = desc.get("resources")
    if not isinstance(resources, list) or not resources:
        raise ValueError(f"{DESCRIPTOR}: 'resources' is missing or empty")
    names = [r.get("name") if isinstance(r, dict) else None for r in resources]
    if sorted(map(str, names)) != sorted(TABLES):
        raise ValueError(f"{DESCRIPTOR}: resources are {names}, expected exactly {list(TABLES)}")
    for res in resources:
        _check_resource(res)
    return desc


def _check_resource(res: dict) -> None:
    name = res["name"]
    where = f"{DESCRIPTOR} resource {name}"
    if res.get("path") != f"{name}.csv":
        raise ValueError(f"{where}: path is {res.get('path')!r}, expected '{name}.csv'")
    if res.get("profile") != "tabular-data-resource":
        raise ValueError(f"{where}: profile is {res.get('profile')!r}, expected 'tabular-data-resource'")
    sources = res.get("sources")
    if not isinstance(sources, list) or not sources:
        raise ValueError(f"{where}: 'sources' is missing or empty (every resource needs at least one "
                         "source with a title)")
    for k, src in enumerate(sources, 1):
        if not isinstance(src, dict) or not isinstance(src.get("title"), str) or not src["title"].strip():
            raise ValueError(f"{where}, source {k}: needs a non-empty 'title'")
        if "path" in src and (not isinstance(src["path"], str) or not src["path"].strip()):
            raise ValueError(f"{where}, source {k}: 'path' is empty")
        if "commit" in src and not (isinstance(src["commit"], str) and _HEX40.fullmatch(src["commit"])):
            raise ValueError(f"{where}, source {k}: commit {src['commit']!r} is not a 40-digit hex git hash")
        if "sha256" in src and not (isinstance(src["sha256"], str) and _HEX64.fullmatch(src["sha256"])):
            raise ValueError(f"{where}, source {k}: sha256 {src['sha256']!r} is not 64 hex digits")
    sch = res.get("schema")
    if not isinstance(sch, dict) or not isinstance(sch.get("fields"), list) or not sch["fields"]:
        raise ValueError(f"{where}: 'schema' with a non-empty 'fields' list is missing")
    seen: set[str] = set()
    for fld in sch["fields"]:
        fname = fld.get("name") if isinstance(fld, dict) else None
        if not isinstance(fname, str) or not fname:
            raise ValueError(f"{where}: a field has no name")
        fw = f"{where}, field {fname}"
        if fname in seen:
            raise ValueError(f"{fw}: the field name is repeated")
        seen.add(fname)
        ftype = fld.get("type")
        if ftype not in _TYPES:
            raise ValueError(f"{fw}: type {ftype!r} is not one of {', '.join(_TYPES)}")
        cons = fld.get("constraints", {})
        if not isinstance(cons, dict):
            raise ValueError(f"{fw}: 'constraints' must be an object")
        known = {"required", "unique", "minimum", "maximum", "enum", "pattern"}
        if set(cons) - known:
            raise ValueError(f"{fw}: unsupported constraint(s) {sorted(set(cons) - known)} "
                             f"(supported: {', '.join(sorted(known))})")
        if ftype in ("integer", "number"):
            unit = fld.get("unit")
            if not isinstance(unit, str) or not unit.strip():
                raise ValueError(f"{fw}: numeric field without a 'unit'")
            expected = _NUMERIC.get(name, {}).get(fname)
            if expected is None:
                raise ValueError(f"{fw}: numeric field unknown to replicate.data (no SI conversion defined)")
            if unit != expected[1]:
                raise ValueError(f"{fw}: unit {unit!r} is not the expected {expected[1]!r} "
                                 "(the loader converts from that unit)")
            if "unitField" in fld and fld["unitField"] not in [f.get("name") for f in sch["fields"]]:
                raise ValueError(f"{fw}: unitField {fld['unitField']!r} is not a field of the table")
        elif fname in _NUMERIC.get(name, {}):
            raise ValueError(f"{fw}: type {ftype!r}, expected a numeric type")
        for bound in ("minimum", "maximum"):
            if bound in cons and (ftype == "string" or isinstance(cons[bound], bool)
                                  or not isinstance(cons[bound], (int, float))):
                raise ValueError(f"{fw}: constraint {bound} must be a number on a numeric field")
        if "enum" in cons and (not isinstance(cons["enum"], list) or not cons["enum"]):
            raise ValueError(f"{fw}: constraint enum must be a non-empty list")
        if "pattern" in cons:
            try:
                re.compile(cons["pattern"])
            except (re.error, TypeError) as exc:
                raise ValueError(f"{fw}: constraint pattern is not a valid regular expression ({exc})") from None
    pk = sch.get("primaryKey")
    pk = [pk] if isinstance(pk, str) else pk
    if not isinstance(pk, list) or not pk:
        raise ValueError(f"{where}: schema has no primaryKey")
    for key in pk:
        if key not in seen:
            raise ValueError(f"{where}: primaryKey field {key!r} is not a field of the table")


def _resource(desc: dict, name: str) -> dict:
    if name not in TABLES:
        raise ValueError(f"unknown table {name!r} (tables: {', '.join(TABLES)})")
    return next(r for r in desc["resources"] if r["name"] == name)


# --------------------------------------------------------------------------------------------
# table checks


def _read_csv(path: Path) -> list[tuple[int, list[str]]]:
    """Return ``[(line number, cells), ...]`` for every record of a CSV file (header included)."""
    fname = path.name
    if not path.is_file():
        raise ValueError(f"{fname}: file not found in {path.parent}")
    try:
        text = path.read_text(encoding="utf-8")
    except UnicodeDecodeError as exc:
        raise ValueError(f"{fname}: not valid UTF-8 text ({exc.reason} at byte {exc.start})") from None
    records = []
    reader = csv.reader(text.splitlines(keepends=True), strict=True)
    start = 1
    try:
        for cells in reader:
            records.append((start, cells))
            start = reader.line_num + 1
    except csv.Error as exc:
        raise ValueError(f"{fname} line {reader.line_num}: malformed CSV ({exc})") from None
    return records


def check_rows(resource: dict, records: list[tuple[int, list[str]]], fname: str | None = None) -> dict[str, list]:
    """Check CSV records against a resource's Table Schema; return the typed columns.

    Parameters
    ----------
    resource : dict
        A resource of the descriptor (as returned inside :func:`read_descriptor`).
    records : list of (int, list of str)
        ``(line number, cells)`` for the header and every data row, as in the file.
    fname : str, optional
        File name used in messages; defaults to the resource's path.

    Returns
    -------
    dict of str to list
        Column name (as in the CSV) to the list of typed values (``int``, ``float``, ``str`` or
        ``None`` for an empty cell).

    Raises
    ------
    ValueError
        On the first problem, naming the file, the row, the line, the column, the value and
        what is allowed.
    """
    fname = fname or resource["path"]
    fields = resource["schema"]["fields"]
    names = [f["name"] for f in fields]
    if not records or records[0][1] == []:
        raise ValueError(f"{fname} line 1: the file is empty or starts with a blank line; "
                         f"expected the header {','.join(names)}")
    header = records[0][1]
    for col in names:
        if col not in header:
            raise ValueError(f"{fname} line 1 (header), column {col}: the column is missing "
                             f"(expected columns, in order: {','.join(names)})")
    for col in header:
        if col not in names:
            raise ValueError(f"{fname} line 1 (header), column {col}: the column is not in the schema "
                             f"(expected columns, in order: {','.join(names)})")
    if len(set(header)) != len(header):
        dup = next(c for c in header if header.count(c) > 1)
        raise ValueError(f"{fname} line 1 (header), column {dup}: the column appears more than once")
    if header != names:
        k = next(i for i, (a, b) in enumerate(zip(header, names)) if a != b)
        raise ValueError(f"{fname} line 1 (header), column {header[k]}: column {k + 1} is {header[k]!r}, "
                         f"expected {names[k]!r} (expected columns, in order: {','.join(names)})")

    pk = resource["schema"]["primaryKey"]
    pk = [pk] if isinstance(pk, str) else list(pk)
    missing = set(resource["schema"].get("missingValues", [""]))
    columns: dict[str, list] = {n: [] for n in names}
    uniques: dict[str, dict] = {f["name"]: {} for f in fields if f.get("constraints", {}).get("unique")}
    keys: dict[tuple, int] = {}
    bodies: dict[tuple, int] = {}
    for row, (line, cells) in enumerate(records[1:], 1):
        where = f"{fname} row {row} (line {line})"
        if cells == []:
            raise ValueError(f"{fname} line {line}: blank line inside the table; remove it")
        if len(cells) != len(names):
            col = names[len(cells)] if len(cells) < len(names) else f"#{len(cells)} (beyond the header)"
            raise ValueError(f"{where}, column {col}: the row has {len(cells)} cells, the header {len(names)}")
        typed = []
        for fld, raw in zip(fields, cells):
            value = _cell(fld, raw, missing, f"{where}, column {fld['name']}")
            if fld["name"] in uniques and value is not None:
                first = uniques[fld["name"]].setdefault(value, row)
                if first != row:
                    raise ValueError(f"{where}, column {fld['name']}: {raw} is already in row {first}; "
                                     "values of this column must be unique (a duplicated row?)")
            typed.append(value)
        for n, v in zip(names, typed):
            columns[n].append(v)
        key = tuple(typed[names.index(k)] for k in pk)
        first = keys.setdefault(key, row)
        if first != row:
            raise ValueError(f"{where}, column {','.join(pk)}: primary key {','.join(map(str, key))} is "
                             f"already in row {first}; it must be unique (a duplicated row?)")
        body = tuple(c for n, c in zip(names, cells) if n not in pk)
        first = bodies.setdefault(body, row)
        if first != row:
            raise ValueError(f"{where}, column {','.join(pk)}: the row repeats row {first} in every column "
                             "but the primary key (a duplicated row)")
    return columns


def _cell(fld: dict, raw: str, missing: set[str], where: str):
    cons = fld.get("constraints", {})
    if raw in missing:
        if cons.get("required"):
            raise ValueError(f"{where}: the cell is empty, but a value is required")
        return None
    if raw != raw.strip():
        raise ValueError(f"{where}: {raw!r} has leading or trailing whitespace")
    ftype = fld["type"]
    if ftype == "integer":
        if not _INTEGER_RE.fullmatch(raw):
            raise ValueError(f"{where}: {raw!r} is not an integer")
        value: Any = int(raw)
    elif ftype == "number":
        if not _NUMBER_RE.fullmatch(raw):
            raise ValueError(f"{where}: {raw!r} is not a number")
        value = float(raw)
        if not math.isfinite(value):
            raise ValueError(f"{where}: {raw!r} is not a finite number")
    else:
        value = raw
    if "enum" in cons and value not in cons["enum"]:
        allowed = ", ".join(_fmt(v) for v in cons["enum"])
        shown = raw if ftype != "string" else repr(raw)
        raise ValueError(f"{where}: {shown} is not one of the allowed values: {allowed}")
    if "minimum" in cons and value < cons["minimum"]:
        raise ValueError(f"{where}: {raw} is below the minimum {_fmt(cons['minimum'])}")
    if "maximum" in cons and value > cons["maximum"]:
        raise ValueError(f"{where}: {raw} is above the maximum {_fmt(cons['maximum'])}")
    if "vocabulary" in fld:
        allowed = [v["value"] for v in fld["vocabulary"]]
        tags = raw.split(fld.get("separator", ";"))
        for tag in tags:
            if tag not in allowed:
                raise ValueError(f"{where}: {tag!r} is not in the vocabulary ({', '.join(allowed)})")
            if tags.count(tag) > 1:
                raise ValueError(f"{where}: {tag!r} appears more than once")
    if "pattern" in cons and not re.fullmatch(cons["pattern"], raw):
        raise ValueError(f"{where}: {raw!r} does not match the pattern {cons['pattern']}")
    return value


def _check_table(name: str, desc: dict, data_dir: Path) -> dict[str, list]:
    res = _resource(desc, name)
    return check_rows(res, _read_csv(data_dir / res["path"]), res["path"])


def to_frame(name: str, resource: dict, columns: dict[str, list]) -> pd.DataFrame:
    """Convert checked columns (see :func:`check_rows`) into the loaded SI DataFrame of a table.

    Parameters
    ----------
    name : str
        Table name (``"shots"``, ``"cases"``, ``"paper_constants"`` or ``"mass_loss"``).
    resource : dict
        The table's resource in the descriptor.
    columns : dict of str to list
        Typed columns as returned by :func:`check_rows`.

    Returns
    -------
    pandas.DataFrame
        Numbers as ``float64`` in SI units, required integers as ``int64``, optional integers as
        nullable ``Int64``, strings as ``str`` with ``""`` for an empty cell.
    """
    out: dict[str, pd.Series] = {}
    for fld in resource["schema"]["fields"]:
        n, values = fld["name"], columns[fld["name"]]
        required = fld.get("constraints", {}).get("required", False)
        if fld["type"] in ("integer", "number"):
            si_name, _, factor = _NUMERIC[name][n]
            if fld["type"] == "integer":
                dtype = "int64" if required else "Int64"
                series = pd.Series([pd.NA if v is None else v for v in values], dtype=dtype)
            else:
                series = pd.Series([math.nan if v is None else v * factor for v in values], dtype="float64")
            out[si_name] = series
        else:
            out[_RENAME.get(name, {}).get(n, n)] = pd.Series(["" if v is None else v for v in values], dtype=str)
    df = pd.DataFrame(out)
    if name == "shots":
        df = df[_SHOTS_ORDER]
    return df


# --------------------------------------------------------------------------------------------
# public API


def load(name: str, data_dir: str | Path | None = None) -> pd.DataFrame:
    """Load one table, validated, in SI units.

    Parameters
    ----------
    name : {"shots", "cases", "paper_constants", "mass_loss"}
        The table (the file stem of its CSV).
    data_dir : str or Path, optional
        Folder with ``datapackage.json`` and the CSV files; defaults to the project's ``data/``.

    Returns
    -------
    pandas.DataFrame
        One row per data row of the CSV. Lengths in m, stresses in Pa, masses in kg, densities in
        kg/m^3, velocities in m/s, areas in m^2, ``c0`` in s^2/m^2; the unit is the suffix of the
        column name. For ``shots`` the columns are ``shot_id, compilation_row, set, paper_case``
        (nullable ``Int64``), ``flags`` (``;``-separated, ``""`` if none), ``projectile_material,
        projectile_uts_Pa, projectile_yield_strength_Pa, projectile_mass_kg, projectile_diameter_m,
        projectile_length_m, crh, projectile_density_kg_m3, target_label, target_density_kg_m3,
        target_strength_Pa, target_thickness_m, target_face_area_m2, striking_velocity_m_s,
        depth_m, cited_article, reference_key, compilation_author_label``.

    Raises
    ------
    ValueError
        If the name is unknown, or the descriptor or the table breaks its schema (one-line
        message naming the file, row, line, column, value and what is allowed).

    Examples
    --------
    >>> shots = load("shots")
    >>> case3 = shots[shots.paper_case == 3]
    """
    ddir = _dir(data_dir)
    desc = read_descriptor(ddir)
    res = _resource(desc, name)
    columns = _check_table(name, desc, ddir)
    if name == "paper_constants":
        _check_paper_constants(columns)
    return to_frame(name, res, columns)


def _check_paper_constants(cols: dict[str, list]) -> None:
    for row, (value, unit, pval, punit) in enumerate(
            zip(cols["value"], cols["unit"], cols["paper_value"], cols["paper_unit"]), 1):
        where = f"paper_constants.csv row {row} (line {row + 1})"
        si_unit, factor = _PAPER_UNITS.get(punit or "", (unit, 1.0))
        if punit and punit not in _PAPER_UNITS:
            raise ValueError(f"{where}, column paper_unit: {punit!r} is not a known paper unit "
                             f"({', '.join(_PAPER_UNITS)}, or empty)")
        if si_unit != unit:
            raise ValueError(f"{where}, column unit: {unit!r} does not match paper_unit {punit!r} "
                             f"(expected {si_unit!r})")
        if not math.isclose(value, pval * factor, rel_tol=1e-12, abs_tol=0.0):
            raise ValueError(f"{where}, column value: {_fmt(value)} is not paper_value {_fmt(pval)} "
                             f"{punit} in {unit} ({_fmt(pval * factor)})")


def _cross_check(tables: dict[str, pd.DataFrame], desc: dict) -> None:
    shots, cases, consts, ml = (tables[n] for n in TABLES)
    # every set has one paper_case and one reference_key
    for key in ("paper_case", "reference_key"):
        for set_name, grp in shots.groupby("set", sort=False):
            vals = grp[key].astype(object).where(grp[key].notna(), "").unique()
            if len(vals) > 1:
                row = int(grp.index[(grp[key].astype(object).where(grp[key].notna(), "") != vals[0])][0]) + 1
                raise ValueError(f"shots.csv row {row} (line {row + 1}), column {key}: set {set_name!r} "
                                 f"mixes values {', '.join(map(str, vals))}; one value per set")
    # the sets enumerated in the three schemas agree with the sets present in shots.csv
    present = sorted(shots["set"].unique())
    for res_name, fld in (("shots", "set"), ("cases", "shots_set"), ("mass_loss", "set")):
        f = next(f for f in _resource(desc, res_name)["schema"]["fields"] if f["name"] == fld)
        enum = sorted(f.get("constraints", {}).get("enum", []))
        if enum != present:
            raise ValueError(f"{DESCRIPTOR} resource {res_name}, field {fld}: enum {enum} differs from the "
                             f"sets present in shots.csv {present}")
    # each case's shots_set holds shots of that case, and every paper_case shot is in a case's set
    for row, c in enumerate(cases.itertuples(index=False), 1):
        sel = shots[shots["set"] == c.shots_set]
        if not (sel["paper_case"] == c.case).all():
            raise ValueError(f"cases.csv row {row} (line {row + 1}), column shots_set: the shots of set "
                             f"{c.shots_set!r} do not all have paper_case {c.case} in shots.csv")
    stray = shots[shots["paper_case"].notna() & ~shots["set"].isin(cases["shots_set"])]
    if len(stray):
        row = int(stray.index[0]) + 1
        raise ValueError(f"shots.csv row {row} (line {row + 1}), column paper_case: "
                         f"{stray['paper_case'].iloc[0]} but set {stray['set'].iloc[0]!r} is no case's "
                         "shots_set in cases.csv")
    # cases.csv repeats the paper's constants: they must agree with paper_constants.csv
    by_name = dict(zip(consts["name"], consts["value"]))
    for row, c in enumerate(cases.itertuples(index=False), 1):
        for col, const in (("forcing_A_Pa", "A"), ("forcing_B_Pa_s_m", "B"), ("forcing_C_kg_m3", "C"),
                           ("c0_s2_m2", "c0")):
            key = f"{const}_case{c.case}"
            if key not in by_name:
                raise ValueError(f"paper_constants.csv: no row named {key!r} (needed by cases.csv row {row})")
            if not math.isclose(getattr(c, col), by_name[key], rel_tol=1e-12, abs_tol=0.0):
                raise ValueError(f"cases.csv row {row} (line {row + 1}), column {col}: {_fmt(getattr(c, col))} "
                                 f"differs from {key} = {_fmt(by_name[key])} in paper_constants.csv")
    # mass-loss points agree with the case of their set
    set_case = shots.groupby("set")["paper_case"].first()
    for row, p in enumerate(ml.itertuples(index=False), 1):
        expected = set_case.get(p.set)
        if not pd.isna(p.paper_case) and (pd.isna(expected) or int(p.paper_case) != int(expected)):
            raise ValueError(f"mass_loss.csv row {row} (line {row + 1}), column paper_case: {p.paper_case} "
                             f"but the shots of set {p.set!r} have paper_case "
                             f"{'empty' if pd.isna(expected) else int(expected)}")


def validate(data_dir: str | Path | None = None) -> dict[str, int]:
    """Validate the descriptor, every table, and the consistency between tables.

    Cross-table checks: one ``paper_case`` and one ``reference_key`` per set; the set names
    enumerated in the schemas equal the sets of ``shots.csv``; each case's ``shots_set`` holds
    that case's shots and no other shot has a ``paper_case``; ``cases.csv`` agrees with
    ``paper_constants.csv`` (A, B, C, c0); each mass-loss point's ``paper_case`` is its set's.

    Parameters
    ----------
    data_dir : str or Path, optional
        Folder to check; defaults to the project's ``data/``.

    Returns
    -------
    dict of str to int
        Number of data rows of each table.

    Raises
    ------
    ValueError
        On the first problem found (one-line message naming file, row, line and column).
    """
    ddir = _dir(data_dir)
    desc = read_descriptor(ddir)
    tables = {n: load(n, ddir) for n in TABLES}
    _cross_check(tables, desc)
    return {n: len(t) for n, t in tables.items()}


def _sources_text(res: dict) -> str:
    parts = []
    for s in res["sources"]:
        extra = [f"{k} {s[k]}" for k in ("commit", "sha256") if k in s]
        parts.append(s["title"] + (f" ({', '.join(extra)})" if extra else ""))
    return " | ".join(parts)


def describe(data_dir: str | Path | None = None) -> pd.DataFrame:
    """Tidy overview of the tables, for the book's data appendix.

    Parameters
    ----------
    data_dir : str or Path, optional
        Folder to describe; defaults to the project's ``data/``.

    Returns
    -------
    pandas.DataFrame
        One row per table with columns ``name``, ``path``, ``title``, ``rows`` (data rows),
        ``columns`` (number of columns in the CSV), ``description`` and ``sources`` (titles
        joined by ``" | "``, with commit and sha256 where the descriptor gives them).
    """
    ddir = _dir(data_dir)
    counts = validate(ddir)
    desc = read_descriptor(ddir)
    rows = []
    for n in TABLES:
        res = _resource(desc, n)
        rows.append({"name": n, "path": res["path"], "title": res.get("title", ""), "rows": counts[n],
                     "columns": len(res["schema"]["fields"]), "description": res.get("description", ""),
                     "sources": _sources_text(res)})
    return pd.DataFrame(rows)


def schema(name: str, data_dir: str | Path | None = None) -> pd.DataFrame:
    """Field list of one table with units, for the book's data appendix.

    Parameters
    ----------
    name : {"shots", "cases", "paper_constants", "mass_loss"}
        The table.
    data_dir : str or Path, optional
        Folder with ``datapackage.json``; defaults to the project's ``data/``.

    Returns
    -------
    pandas.DataFrame
        One row per CSV column: ``field`` (name in the CSV), ``loaded_as`` (name in the DataFrame
        of :func:`load`), ``type``, ``unit`` (in the CSV), ``loaded_unit`` (SI), ``required``,
        ``constraints`` (text) and ``description``.
    """
    desc = read_descriptor(data_dir)
    res = _resource(desc, name)
    si_of = {"mm": "m", "MPa": "Pa"}
    rows = []
    for fld in res["schema"]["fields"]:
        n = fld["name"]
        cons = dict(fld.get("constraints", {}))
        required = bool(cons.pop("required", False))
        text = []
        for k, v in cons.items():
            if k == "enum":
                v = ", ".join(map(_fmt, v)) if len(v) <= 6 else f"{len(v)} values (see datapackage.json)"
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
        if n in _NUMERIC.get(name, {}):
            loaded = _NUMERIC[name][n][0]
        else:
            loaded = _RENAME.get(name, {}).get(n, n)
        rows.append({"field": n, "loaded_as": loaded, "type": fld["type"], "unit": unit,
                     "loaded_unit": si_of.get(unit, unit), "required": required,
                     "constraints": "; ".join(text), "description": fld.get("description", "")})
    return pd.DataFrame(rows)


# --------------------------------------------------------------------------------------------
# command line


def _cli(args: argparse.Namespace) -> int:
    ddir = _dir(args.data_dir)
    if args.check:
        counts = validate(ddir)
        print(f"data OK: {DESCRIPTOR} and {len(counts)} tables in {ddir} are valid ("
              + ", ".join(f"{n} {k} rows" for n, k in counts.items()) + ")")
        return 0
    table = describe(ddir)
    for t in table.itertuples(index=False):
        print(f"{t.name:<16} {t.rows:>4} rows  {t.path}: {t.title}")
        for s in t.sources.split(" | "):
            print(f"{'':<16}   source: {s}")
    return 0


def register_cli(subparsers) -> argparse.ArgumentParser:
    """Add the ``data`` subcommand to an ``argparse`` subparsers object.

    ``replicate data`` lists the tables with their row counts and sources; ``replicate data
    --check`` validates everything (exit status 0), and raises ``ValueError`` on the first
    problem (the caller turns it into a one-line error and a non-zero exit status).

    Parameters
    ----------
    subparsers : argparse._SubParsersAction
        As returned by ``ArgumentParser.add_subparsers()``.

    Returns
    -------
    argparse.ArgumentParser
        The new subparser; its handler is set with ``set_defaults(func=...)`` and returns the
        exit status.
    """
    p = subparsers.add_parser(
        "data", help="list the data tables (rows, sources) or check them",
        description="List the data tables of data/datapackage.json with their row counts and sources, "
                    "or check every table against its schema with --check.")
    p.add_argument("--check", action="store_true",
                   help="validate the descriptor and every table; non-zero exit status on any problem")
    p.add_argument("--data-dir", type=Path, default=None, metavar="DIR",
                   help="data folder (default: the project's data/)")
    p.set_defaults(func=_cli)
    return p
