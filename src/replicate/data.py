"""The project's data tables in SI units, from the Frictionless Data Package that the package
ships (``replicate/datapackage``, in the repository a link to ``data/``; provenance in
``data/README.md``). ``frictionless`` checks what a Table Schema says; this module what it cannot
(no BOM or NUL byte, files of the folder itself, units that the field names end in, finite
numbers), and :func:`validate` runs :mod:`replicate.datacheck`. A problem is a ``ValueError``
naming file, data row (1-based), line, column, value and what is allowed.
"""

from __future__ import annotations

import copy
import json
import math
import os
from importlib import resources
from pathlib import Path

import pandas as pd

from . import _validate as check

#: The data package shipped inside the package (in the repository: a link to ``data/``).
DATA_DIR = Path(str(resources.files("replicate") / "datapackage"))
#: Name of the Data Package descriptor inside the data folder.
DESCRIPTOR = "datapackage.json"
#: The tables, in the order of the descriptor.
TABLES = ("shots", "cases", "paper_constants", "second_transcription", "mass_loss")
#: Unit of a numeric field -> (SI unit, factor to SI). A field's name ends in its unit (``/`` and
#: spaces as ``_``, no ``^``: ``kg/m^3`` is ``_kg_m3``), dimensionless fields ("1") in none.
UNITS = {"mm": ("m", 1e-3), "MPa": ("Pa", 1e6)} | {
    u: (u, 1.0) for u in ("1", "m", "m^2", "kg", "kg/m^3", "Pa", "Pa s/m", "m/s", "s^2/m^2")
}
# Columns whose loaded name is not the CSV name with its unit suffix made SI.
_RENAME = {
    "projectile_yield_MPa": "projectile_yield_strength_Pa",
    "target_fc_MPa": "target_strength_Pa",
    "penetration_depth_mm": "depth_m",
    "penetration_depth_m": "depth_m",
    "compilation_target_label": "target_label",
}
# Column order of the loaded shots table.
# fmt: off
_SHOTS_ORDER = [
    "shot_id", "compilation_row", "set", "paper_case", "flags", "projectile_material",
    "projectile_uts_Pa", "projectile_yield_strength_Pa", "projectile_mass_kg",
    "projectile_diameter_m", "projectile_length_m", "crh", "projectile_density_kg_m3",
    "target_label", "target_density_kg_m3", "target_strength_Pa", "target_thickness_m",
    "target_face_area_m2", "striking_velocity_m_s", "depth_m", "cited_article", "reference_key",
    "compilation_author_label", "original_shot", "original_table",
]
# fmt: on


def _suffix(unit: str) -> str:
    return "" if unit == "1" else "_" + unit.replace(" ", "_").replace("/", "_").replace("^", "")


def folder(data_dir: str | Path | None) -> Path:
    """The data folder ``data_dir`` as a Path (:data:`DATA_DIR` if None); ``TypeError`` if it is
    not a str or path, ``ValueError`` if it is no folder."""
    if data_dir is None:
        return DATA_DIR
    if not isinstance(data_dir, (str, os.PathLike)):
        raise check.InputTypeError(
            f"data_dir must be a folder path (str or Path), got {data_dir!r:.60}"
        )
    if not Path(data_dir).is_dir():
        raise ValueError(f"data_dir {str(data_dir)!r} is not a folder")
    return Path(data_dir)


def read_text(path: Path, bom: bool = False) -> str:
    """A file of the data package as UTF-8 text (line endings kept); ``ValueError`` naming the
    file and line if it is missing, not UTF-8, or holds a NUL byte or (unless ``bom``, then it is
    skipped) a byte-order mark: frictionless accepts both."""
    if not path.is_file():
        raise ValueError(f"{path.name}: file not found in {path.parent}")
    raw = path.read_bytes()
    if raw.startswith(b"\xef\xbb\xbf") and not bom:
        raise ValueError(
            f"{path.name} line 1: starts with a UTF-8 byte-order mark; save it without one"
        )
    if b"\x00" in raw:
        line = raw[: raw.index(b"\x00")].count(b"\n") + 1
        raise ValueError(f"{path.name} line {line}: holds a NUL byte (a binary or damaged file?)")
    try:
        return raw.decode("utf-8-sig" if bom else "utf-8")
    except UnicodeDecodeError as exc:
        raise ValueError(
            f"{path.name}: not valid UTF-8 text ({exc.reason} at byte {exc.start})"
        ) from None


def read_descriptor(data_dir: str | Path | None = None) -> dict:
    """The descriptor of ``data_dir`` (default :data:`DATA_DIR`) as a dict, checked for what the
    loader relies on and frictionless would read elsewhere: exactly :data:`TABLES`, paths that are
    file names of the folder, inline schemas, dialects and profiles (never fetched), numeric
    units of :data:`UNITS` that the field names end in (``ValueError`` otherwise)."""
    try:
        desc = json.loads(read_text(folder(data_dir) / DESCRIPTOR))
    except json.JSONDecodeError as exc:
        raise ValueError(
            f"{DESCRIPTOR} line {exc.lineno}, column {exc.colno}: invalid JSON: {exc.msg}"
        ) from None
    # a malformed file, not a wrong argument: ValueError like every other data problem
    if not isinstance(desc, dict) or not isinstance(desc.get("resources"), list):
        raise ValueError(f"{DESCRIPTOR}: needs a JSON object with a list of 'resources'")  # noqa: TRY004
    if desc.get("profile", "tabular-data-package") != "tabular-data-package":
        raise ValueError(
            f"{DESCRIPTOR}: profile must be 'tabular-data-package', got {desc['profile']!r:.80}"
        )
    names = [r.get("name") if isinstance(r, dict) else None for r in desc["resources"]]
    if sorted(map(str, names)) != sorted(TABLES):
        raise ValueError(f"{DESCRIPTOR}: resources are {names}, expected exactly {list(TABLES)}")
    for res in desc["resources"]:
        path, sch = res.get("path"), res.get("schema")
        fields = sch.get("fields") if isinstance(sch, dict) else None
        if not isinstance(path, str) or Path(path).name != path or path.startswith("."):
            wrong = f"path must be the name of a file in the data folder, got {path!r:.80}"
        elif res.get("profile", "tabular-data-resource") != "tabular-data-resource":
            wrong = f"profile must be 'tabular-data-resource', got {res['profile']!r:.80}"
        elif not isinstance(res.get("dialect", {}), dict):
            wrong = f"dialect must be an object, got {res['dialect']!r:.80}"
        elif not isinstance(fields, list) or not all(
            isinstance(f, dict) and isinstance(f.get("name"), str) for f in fields
        ):
            wrong = f"schema must be an object with a list of named 'fields', got {sch!r:.80}"
        else:
            wrong = None
        if wrong:
            raise ValueError(f"{DESCRIPTOR} resource {res['name']}: {wrong}")
        for fld in (f for f in fields if f.get("type") in ("integer", "number")):
            place = f"{DESCRIPTOR} resource {res['name']}, field {fld['name']}"
            unit = fld.get("unit")
            if not isinstance(unit, str) or not unit.strip():
                raise ValueError(f"{place}: numeric field without a 'unit'")
            if res["name"] == "paper_constants" and unit.startswith("per row: see field "):
                continue  # paper_constants' value and paper_value: the unit is in another column
            if unit not in UNITS:
                raise ValueError(f"{place}: unit {unit!r} is not one of {', '.join(UNITS)}")
            named = max((u for u in UNITS if u != "1" and fld["name"].endswith(_suffix(u))),
                        key=len, default="1")  # fmt: skip
            if unit != named:
                raise ValueError(
                    f"{place}: unit {unit!r} is not the expected {named!r} (the unit the column's "
                    "name ends in, which the loader converts from)"
                )
    return desc


def loaded_name(fld: dict) -> str:
    """The column's name once loaded: :data:`_RENAME`, or the unit suffix made SI."""
    name, unit = fld["name"], fld.get("unit", "1")
    if name in _RENAME or unit not in UNITS or UNITS[unit][1] == 1.0:
        return _RENAME.get(name, name)
    return name[: -len(_suffix(unit))] + _suffix(UNITS[unit][0])


def resource(desc: dict, name: str) -> dict:
    """The resource ``name`` (one of :data:`TABLES`) of a descriptor; ``ValueError`` otherwise."""
    if name not in TABLES:
        raise ValueError(f"unknown table {name!r} (tables: {', '.join(TABLES)})")
    return next(r for r in desc["resources"] if r["name"] == name)


def field(res: dict, name: str) -> dict:
    """The field ``name`` of a resource's schema; ``ValueError`` if the schema has none."""
    for fld in res["schema"]["fields"]:
        if fld["name"] == name:
            return fld
    raise ValueError(f"{DESCRIPTOR} resource {res['name']}: no field {name!r} in the schema")


def where(fname: str, line: int, column: str) -> str:
    """``"file row R (line L), column C"`` for the data row on ``line`` (the header is line 1)."""
    return f"{fname} row {line - 1} (line {line}), column {column}"


def _message(fname: str, error) -> str:
    """One line for a frictionless error: file, data row (and line), column, cell, what is wrong."""
    row, label = getattr(error, "row_number", None), getattr(error, "label", None)
    col = getattr(error, "field_name", None) or label
    place = f"{fname} row {row - 1} (line {row})" if row else fname
    place += (" line 1 (header)" if col and not row else "") + (f", column {col}" if col else "")
    cell = getattr(error, "cell", None)
    cell = None if error.type == "constraint-error" and cell == "None" else cell  # an empty cell
    shown = f"{cell!r}: " if cell else (f"header {label!r}: " if label and not row else "")
    return f"{place}: {shown}{error.title.lower()}" + (f" ({error.note})" if error.note else "")


def load(name: str, data_dir: str | Path | None = None) -> pd.DataFrame:
    """Table ``name`` (one of :data:`TABLES`) of ``data_dir`` (default :data:`DATA_DIR`) in SI
    units, the unit the suffix of the column name: ``float64``, integers ``int64`` (optional ones
    ``Int64``), strings ``str`` (``""`` if empty). ``ValueError`` for an unknown name or a table
    that breaks its Table Schema (keys and the project's checks: :func:`validate`).

    Examples
    --------
    >>> shots = load("shots")
    >>> case3 = shots[shots.paper_case == 3]
    """
    import frictionless  # 0.13 s to import, once

    ddir = folder(data_dir)
    res = resource(read_descriptor(ddir), name)
    fname, fields = res["path"], res["schema"]["fields"]
    read_text(ddir / fname)
    numbers = [k for k, f in enumerate(fields) if f["type"] == "number"]
    rows = []
    try:  # the descriptor as a dict and the folder as basepath: no path is read as URL or glob
        with frictionless.Resource(copy.deepcopy(res), basepath=str(ddir)) as table:
            errors = list(table.header.errors)
            for row in [] if errors else table.row_stream:
                # a row with too few or too many cells: say that before its cells' errors
                errors = sorted(
                    row.errors, key=lambda e: e.type not in ("missing-cell", "extra-cell")
                )
                if errors:
                    break
                values = row.to_list()
                for k in numbers:  # frictionless reads nan, inf and 1e999 as numbers
                    if values[k] is not None and not math.isfinite(values[k]):
                        raise ValueError(
                            f"{where(fname, row.row_number, fields[k]['name'])}: "
                            f"{row.cells[k]!r} is not a finite number"
                        )
                rows.append(values)
    except frictionless.FrictionlessException as exc:
        raise ValueError(f"{fname}: {exc.error.message}") from None
    if errors:
        raise ValueError(_message(fname, errors[0]))
    frame = pd.DataFrame(rows, columns=[f["name"] for f in fields], dtype=object)
    for fld in fields:
        col = frame[fld["name"]]
        if fld["type"] == "integer":
            required = fld.get("constraints", {}).get("required", False)
            frame[fld["name"]] = col.astype("int64" if required and col.notna().all() else "Int64")
        elif fld["type"] == "number":
            frame[fld["name"]] = col.astype("float64") * UNITS.get(fld["unit"], ("", 1.0))[1]
        else:
            frame[fld["name"]] = col.fillna("").astype(str)
    frame = frame.rename(columns={f["name"]: loaded_name(f) for f in fields})
    if name != "shots":
        return frame
    if missing := sorted(set(_SHOTS_ORDER) - set(frame.columns)):
        raise ValueError(f"{DESCRIPTOR} resource shots: no field loads as {', '.join(missing)}")
    return frame[_SHOTS_ORDER]


def validate(data_dir: str | Path | None = None) -> dict[str, int]:
    """Check the package in ``data_dir`` (default :data:`DATA_DIR`) completely: every table
    against its Table Schema (``frictionless``, keys included), then
    :func:`replicate.datacheck.project_problems`. Returns the number of data rows of each table;
    ``ValueError`` lists every problem, one line each."""
    import frictionless

    from . import datacheck  # it imports this module

    ddir = folder(data_dir)
    desc = read_descriptor(ddir)
    for name in TABLES:
        read_text(ddir / resource(desc, name)["path"])
    report = frictionless.Package(copy.deepcopy(desc), basepath=str(ddir)).validate()
    problems = [f"{DESCRIPTOR}: {e.message}" for e in report.errors]
    for task in report.tasks:
        problems += [_message(Path(task.place).name, e) for e in task.errors]
    if not problems:
        tables = {n: load(n, ddir) for n in TABLES}
        try:
            problems = datacheck.project_problems(desc, tables)
        except KeyError as exc:  # a column renamed in both schema and CSV: the checks need it
            problems = [f"{DESCRIPTOR}: the project's checks need the column {exc}, missing"]
    if problems:
        raise ValueError("\n".join(problems))
    return {n: len(t) for n, t in tables.items()}


def describe(data_dir: str | Path | None = None) -> pd.DataFrame:
    """The tables of ``data_dir`` (validated first), one row each: ``name``, ``path``, ``title``,
    ``rows``, ``columns``, ``description`` and ``sources`` (titles with commit and sha256, joined
    by ``" | "``)."""
    counts = validate(data_dir)
    desc, rows = read_descriptor(data_dir), []
    for res in (resource(desc, n) for n in TABLES):
        sources = []
        for s in res["sources"]:
            extra = ", ".join(f"{k} {s[k]}" for k in ("commit", "sha256") if k in s)
            sources.append(s["title"] + (f" ({extra})" if extra else ""))
        rows.append({
            "name": res["name"], "path": res["path"], "title": res.get("title", ""),
            "rows": counts[res["name"]], "columns": len(res["schema"]["fields"]),
            "description": res.get("description", ""), "sources": " | ".join(sources),
        })  # fmt: skip
    return pd.DataFrame(rows)
