"""The data appendix's tables: the schema of a table, and the second transcription against the
compilation, quantity by quantity."""

from __future__ import annotations

import math

import pandas as pd

from replicate import data


def compare_transcription(shots: pd.DataFrame, tr: pd.DataFrame) -> pd.DataFrame:
    """Compare each row of the second transcription with its ``shots.csv`` row, quantity by quantity.

    Parameters
    ----------
    shots, tr : pandas.DataFrame
        ``load("shots")`` and ``load("second_transcription")`` (SI units).

    Returns
    -------
    pandas.DataFrame
        One row per (series, quantity): ``series``, ``quantity``, ``unit``, ``shots`` (rows
        compared), ``agree`` (rows equal within 1e-9 relative), ``transcription`` and
        ``compilation`` (the distinct values, as text, in the unit given). The projectile length
        of the transcription is shank plus nose; the compilation's target face area is compared
        with pi D^2/4 of the transcription's target diameter D, within 0.1 % (the compilation
        does not say how it rounded its areas).
    """
    s = shots.set_index("compilation_row").loc[tr["compilation_row"]].reset_index()
    t = tr.reset_index(drop=True)
    pairs = {
        "striking velocity": ("m/s", t.striking_velocity_m_s, s.striking_velocity_m_s, 1.0),
        "depth": ("mm", t.depth_m, s.depth_m, 1e3),
        "projectile mass": ("kg", t.projectile_mass_kg, s.projectile_mass_kg, 1.0),
        "projectile diameter": ("mm", t.projectile_diameter_m, s.projectile_diameter_m, 1e3),
        "projectile length": ("mm", t.shank_length_m + t.nose_length_m, s.projectile_length_m, 1e3),
        "concrete strength": ("MPa", t.target_strength_Pa, s.target_strength_Pa, 1e-6),
        "concrete density": ("kg/m^3", t.target_density_kg_m3, s.target_density_kg_m3, 1.0),
        "target length": ("m", t.target_length_m, s.target_thickness_m, 1.0),
        "target face area": (
            "m^2",
            math.pi * t.target_diameter_m**2 / 4,
            s.target_face_area_m2,
            1.0,
        ),
    }
    rows = []
    for series in t["series"].unique():
        sel = (t["series"] == series).to_numpy()
        for quantity, (unit, a, b, f) in pairs.items():
            a, b = a[sel] * f, b[sel] * f
            rel = 1e-3 if quantity == "target face area" else 1e-9
            agree = sum(math.isclose(x, y, rel_tol=rel) for x, y in zip(a, b))
            rows.append({
                "series": series, "quantity": quantity, "unit": unit, "shots": int(sel.sum()),
                "agree": int(agree),
                "transcription": ", ".join(f"{v:.6g}" for v in sorted(set(a.round(9)))),
                "compilation": ", ".join(f"{v:.6g}" for v in sorted(set(b.round(9)))),
            })  # fmt: skip
    return pd.DataFrame(rows)


def _fmt(value) -> str:
    return format(value, ".12g") if isinstance(value, float) else str(value)


def schema(name: str, data_dir=None) -> pd.DataFrame:
    """The fields of table ``name``, one row per CSV column: ``field``, ``loaded_as`` (its name
    in :func:`replicate.data.load`), ``type``, ``unit``, ``loaded_unit`` (SI), ``required``, ``constraints``
    (text) and ``description``."""
    rows = []
    for fld in data.resource(data.read_descriptor(data_dir), name)["schema"]["fields"]:
        cons = dict(fld.get("constraints", {}))
        required = bool(cons.pop("required", False))
        text = []
        for k, v in cons.items():
            if k == "enum":
                shown = (
                    ", ".join(map(_fmt, v))
                    if len(v) <= 6
                    else f"{len(v)} values (see datapackage.json)"
                )
                text.append(f"one of {shown}")
            elif k == "unique":
                text.append("unique")
            elif k != "pattern" or "vocabulary" not in fld:  # such a pattern restates the tags
                text.append(f"{k} {_fmt(v)}")
        if "vocabulary" in fld:
            text.append("tags: " + ", ".join(v["value"] for v in fld["vocabulary"]))
        unit = fld.get("unit", "")
        rows.append({
            "field": fld["name"], "loaded_as": data.loaded_name(fld), "type": fld["type"],
            "unit": unit, "loaded_unit": data.UNITS.get(unit, (unit,))[0], "required": required,
            "constraints": "; ".join(text), "description": fld.get("description", ""),
        })  # fmt: skip
    return pd.DataFrame(rows)
