"""The data appendix's comparison of the second transcription with the compilation."""

from __future__ import annotations

import math

import pandas as pd


def compare_transcription(shots: pd.DataFrame, tr: pd.DataFrame) -> pd.DataFrame:
    """Each quantity of the second transcription ``tr`` against its ``shots`` rows (both as
    ``replicate.data.load`` gives them, SI), one row per series and quantity: ``series``,
    ``quantity``, ``unit``, ``shots`` (rows compared), ``agree`` (rows equal within 1e-9
    relative), ``transcription`` and ``compilation`` (the distinct values as text, in the unit
    given). The transcription's projectile length is shank plus nose; the compilation's target
    face area is compared with pi D^2/4 of the transcription's target diameter D, within 0.1 %
    (the compilation does not say how it rounded its areas)."""
    s = shots.set_index("compilation_row").loc[tr["compilation_row"]].reset_index()
    t = tr.reset_index(drop=True)
    pairs = {  # quantity: unit, transcription, compilation (SI), factor to the unit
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
            rows.append({
                "series": series, "quantity": quantity, "unit": unit, "shots": int(sel.sum()),
                "agree": sum(math.isclose(x, y, rel_tol=rel) for x, y in zip(a, b)),
                "transcription": ", ".join(f"{v:.6g}" for v in sorted(set(a.round(9)))),
                "compilation": ", ".join(f"{v:.6g}" for v in sorted(set(b.round(9)))),
            })  # fmt: skip
    return pd.DataFrame(rows)
