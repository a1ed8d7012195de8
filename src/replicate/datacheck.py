"""The data package's checks that a Table Schema cannot make (``frictionless`` makes the others,
see :func:`replicate.data.validate`): :func:`project_problems`. Every problem is one line naming
the file, the data row (1-based, header not counted) and its line, and the column.
"""

from __future__ import annotations

import functools
import math
import re
from collections.abc import Iterator

import pandas as pd

from .adapters import PROJECTILE_FIELDS, PROJECTILE_KEYS, shot_projectile
from .data import field, loaded_name, where

#: A striking velocity below this (m/s) is a velocity written in km/s: real shots are 100-2000 m/s.
KM_S_BELOW = 20.0
#: A depth below this (mm) in a mm column is a depth written in m: the shallowest shot is 110 mm.
M_IN_MM_BELOW = 10.0
#: paper_constants: unit as printed -> (SI unit, factor); value == paper_value * factor.
PAPER_UNITS = {
    "MPa": ("Pa", 1e6),
    "s^2/km^2": ("s^2/m^2", 1e-6),
    "kg/m^3": ("kg/m^3", 1.0),
    "1": ("1", 1.0),
}
_HEX = {"commit": (re.compile(r"[0-9a-f]{40}"), "a 40-digit hash"),
        "sha256": (re.compile(r"[0-9a-f]{64}"), "64 hex digits")}  # fmt: skip


_fmt = "{:.12g}".format
_close = functools.partial(math.isclose, rel_tol=1e-12, abs_tol=0.0)


def project_problems(desc: dict, tables: dict[str, pd.DataFrame]) -> list[str]:
    """Every problem of a package (descriptor ``desc``, ``tables`` loaded in SI) that passed its
    Table Schema: primary keys, sources with a title, well-formed ``commit`` and ``sha256``; the
    flags' pattern is the vocabulary, no tag repeated; no row repeats another but for its key;
    unit slips a range cannot catch (a velocity of 0 or below :data:`KM_S_BELOW` m/s, a depth
    below :data:`M_IN_MM_BELOW` mm, a projectile that :class:`replicate.Projectile` refuses);
    ``paper_constants``' value is its paper_value converted; the tables agree (one case and key
    per set, the schemas' sets, each case's shots and constants, the mass-loss points' cases, the
    second transcription)."""
    res = {r["name"]: r for r in desc["resources"]}
    return [
        *_descriptor(desc),
        *_vocabulary(res["shots"], tables["shots"]),
        *(p for name, r in res.items() for p in _repeated_rows(r, tables[name])),
        *_plausibility(res, tables),
        *_paper_constants(tables["paper_constants"]),
        *_cross_tables(res, tables),
        *_transcription(tables["shots"], tables["second_transcription"]),
    ]


def _descriptor(desc: dict) -> Iterator[str]:
    for r in desc["resources"]:
        place = f"datapackage.json resource {r['name']}"
        if not r.get("schema", {}).get("primaryKey"):
            yield f"{place}: schema has no primaryKey"
        if not isinstance(r.get("sources"), list) or not r["sources"]:
            yield f"{place}: 'sources' is missing or empty (every resource needs a source)"
            continue
        for k, src in enumerate(r["sources"], 1):
            title = src.get("title") if isinstance(src, dict) else None
            if not isinstance(title, str) or not title.strip():
                yield f"{place}, source {k}: needs a non-empty 'title'"
                continue
            for key, (pattern, shape) in _HEX.items():
                if key in src and not pattern.fullmatch(str(src[key])):
                    yield f"{place}, source {k}: {key} {src[key]!r} is not {shape}"


def _vocabulary(res: dict, shots: pd.DataFrame) -> Iterator[str]:
    """The flags' pattern (checked by frictionless) admits exactly the vocabulary's tags; no tag
    is given twice."""
    fld = field(res, "flags")
    sep, tags = fld.get("separator", ";"), "|".join(v["value"] for v in fld["vocabulary"])
    if fld.get("constraints", {}).get("pattern") != f"({tags})({sep}({tags}))*":
        yield ("datapackage.json resource shots, field flags: the pattern is not the tags of "
               f"the vocabulary joined by {sep!r}: ({tags})({sep}({tags}))*")  # fmt: skip
    for i, text in shots["flags"].items():
        tags = text.split(sep) if text else []
        yield from (f"{where('shots.csv', i + 2, 'flags')}: {t!r} appears more than once"
                    for t in dict.fromkeys(tags) if tags.count(t) > 1)  # fmt: skip


def _repeated_rows(res: dict, table: pd.DataFrame) -> Iterator[str]:
    """Rows equal in every column but the primary key: a row pasted twice under a new key."""
    pk = res["schema"].get("primaryKey", [])
    pk = [pk] if isinstance(pk, str) else list(pk)
    first: dict[tuple, int] = {}
    rows = table.drop(columns=pk, errors="ignore").astype(str).apply(tuple, axis=1)
    for i, cells in rows.items():
        if (j := first.setdefault(cells, i)) != i:
            yield (
                f"{where(res['path'], i + 2, ','.join(pk))}: the row repeats row {j + 1} in every "
                "column but the primary key (a duplicated row)"
            )


def _plausibility(res: dict, tables: dict[str, pd.DataFrame]) -> Iterator[str]:
    for name in ("shots", "mass_loss"):
        for i, v in tables[name]["striking_velocity_m_s"].items():
            place = where(f"{name}.csv", i + 2, "striking_velocity_m_s")
            if v == 0:
                yield f"{place}: 0 m/s; a shot needs a striking velocity > 0"
            elif v < KM_S_BELOW:
                yield (f"{place}: {_fmt(v)} m/s looks like km/s (values are in m/s; did you "
                       f"mean {_fmt(v * 1e3)}?)")  # fmt: skip
    for i, d in tables["shots"]["depth_m"].items():
        if d * 1e3 < M_IN_MM_BELOW:
            yield (
                f"{where('shots.csv', i + 2, 'penetration_depth_mm')}: {_fmt(d * 1e3)} mm looks "
                f"like metres (values are in mm; did you mean {_fmt(d * 1e6)}?)"
            )
    for name in ("shots", "cases"):
        csv_name = {loaded_name(f): f["name"] for f in res[name]["schema"]["fields"]}
        column = {p: csv_name[k] for p, k in zip(PROJECTILE_FIELDS, PROJECTILE_KEYS)}
        for i, row in tables[name].iterrows():
            if row[PROJECTILE_KEYS].isna().any():
                continue  # an incomplete projectile: the schema says which cells may be empty
            try:
                shot_projectile(row)
            except ValueError as exc:
                place = where(f"{name}.csv", i + 2, column[str(exc).split(" ", 1)[0]])
                yield f"{place}: {exc} (the row in SI units)"


def _paper_constants(pc: pd.DataFrame) -> Iterator[str]:
    for i, r in pc.iterrows():
        si_unit, factor = PAPER_UNITS.get(r.paper_unit, (r.unit, 1.0))
        if r.paper_unit and r.paper_unit not in PAPER_UNITS:
            yield (
                f"{where('paper_constants.csv', i + 2, 'paper_unit')}: {r.paper_unit!r} is not a "
                f"known paper unit ({', '.join(PAPER_UNITS)}, or empty)"
            )
        elif si_unit != r.unit:
            yield (
                f"{where('paper_constants.csv', i + 2, 'unit')}: {r.unit!r} does not match "
                f"paper_unit {r.paper_unit!r} (expected {si_unit!r})"
            )
        elif not _close(r.value, r.paper_value * factor):
            yield (
                f"{where('paper_constants.csv', i + 2, 'value')}: {_fmt(r.value)} is not "
                f"paper_value {_fmt(r.paper_value)} {r.paper_unit} in {r.unit} "
                f"({_fmt(r.paper_value * factor)})"
            )


def _cross_tables(res: dict, tables: dict[str, pd.DataFrame]) -> Iterator[str]:
    shots, cases, ml = tables["shots"], tables["cases"], tables["mass_loss"]
    for key in ("paper_case", "reference_key"):
        for set_name, grp in shots.groupby("set", sort=False):
            vals = grp[key].astype(object).where(grp[key].notna(), "")
            if vals.nunique() > 1:
                yield (
                    f"{where('shots.csv', vals.index[vals != vals.iloc[0]][0] + 2, key)}: set "
                    f"{set_name!r} mixes values {', '.join(map(str, vals.unique()))}; one value "
                    "per set"
                )
    present = sorted(shots["set"].unique())
    for name, fld in (("shots", "set"), ("cases", "shots_set"), ("mass_loss", "set")):
        enum = sorted(field(res[name], fld).get("constraints", {}).get("enum", []))
        if enum != present:
            yield (
                f"datapackage.json resource {name}, field {fld}: enum {enum} differs from "
                f"the sets present in shots.csv {present}"
            )
    for i, c in cases.iterrows():
        if not (shots.loc[shots["set"] == c.shots_set, "paper_case"] == c.case).all():
            yield (
                f"{where('cases.csv', i + 2, 'shots_set')}: the shots of set {c.shots_set!r} "
                f"do not all have paper_case {c.case} in shots.csv"
            )
    stray = shots[shots["paper_case"].notna() & ~shots["set"].isin(cases["shots_set"])]
    for i, r in stray.iterrows():
        yield (
            f"{where('shots.csv', i + 2, 'paper_case')}: {r.paper_case} but set {r.set!r} is "
            "no case's shots_set in cases.csv"
        )
    by_name = dict(zip(tables["paper_constants"]["name"], tables["paper_constants"]["value"]))
    for i, c in cases.iterrows():
        for col, const in (("forcing_A_Pa", "A"), ("forcing_B_Pa_s_m", "B"),
                           ("forcing_C_kg_m3", "C"), ("c0_s2_m2", "c0")):  # fmt: skip
            key = f"{const}_case{c.case}"
            if key not in by_name:
                yield (
                    f"paper_constants.csv: no row named {key!r} (needed by cases.csv row {i + 1})"
                )
            elif not _close(c[col], by_name[key]):
                yield (
                    f"{where('cases.csv', i + 2, col)}: {_fmt(c[col])} differs from {key} = "
                    f"{_fmt(by_name[key])} in paper_constants.csv"
                )
    set_case = shots.groupby("set")["paper_case"].first()
    for i, p in ml.iterrows():
        expected = set_case.get(p.set)
        if not pd.isna(p.paper_case) and (pd.isna(expected) or int(p.paper_case) != int(expected)):
            yield (
                f"{where('mass_loss.csv', i + 2, 'paper_case')}: {p.paper_case} but the shots of "
                f"set {p.set!r} have paper_case {'empty' if pd.isna(expected) else int(expected)}"
            )


def _transcription(shots: pd.DataFrame, tr: pd.DataFrame) -> Iterator[str]:
    by_row = shots.set_index("compilation_row")
    for i, t in tr.iterrows():
        place = where("second_transcription.csv", i + 2, "compilation_row")
        if t.compilation_row not in by_row.index:
            yield f"{place}: {t.compilation_row} is no compilation_row of shots.csv"
            continue
        s = by_row.loc[t.compilation_row]
        if not all(_close(s[k], t[k]) for k in ("striking_velocity_m_s", "depth_m")):
            yield (
                f"{place}: shot {t.shot} ({_fmt(t.striking_velocity_m_s)} m/s, "
                f"{_fmt(t.depth_m)} m) does not match shots.csv row {t.compilation_row} "
                f"({_fmt(s.striking_velocity_m_s)} m/s, {_fmt(s.depth_m)} m)"
            )
        if (s.original_shot, s.original_table) != (t.shot, t.original_table):
            yield (
                f"shots.csv compilation_row {t.compilation_row}, column original_shot: "
                f"{s.original_shot!r} ({s.original_table!r}), but second_transcription.csv "
                f"row {i + 1} gives {t.shot!r} ({t.original_table!r})"
            )
    listed = set(tr["compilation_row"])
    for i, s in shots[shots["original_shot"].ne("") | shots["original_table"].ne("")].iterrows():
        if s.compilation_row not in listed:
            yield (
                f"{where('shots.csv', i + 2, 'original_shot')}: {s.original_shot!r} but "
                "second_transcription.csv has no row for this shot"
            )
