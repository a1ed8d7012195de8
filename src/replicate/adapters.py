"""Shot rows of ``data/shots.csv`` (and case rows of ``data/cases.csv``, which name their columns
alike) as model inputs: one :class:`~replicate.Projectile` and one :class:`~replicate.Target` per
row, shared by :mod:`replicate.cases` and every study."""

from __future__ import annotations

import pandas as pd

from .geometry import Projectile
from .target import Target

#: Columns of ``data/shots.csv`` that define a shot's projectile (SI units).
PROJECTILE_KEYS = [
    "projectile_mass_kg",
    "projectile_diameter_m",
    "projectile_length_m",
    "crh",
    "projectile_density_kg_m3",
    "projectile_yield_strength_Pa",
]
#: The :class:`~replicate.Projectile` fields of :data:`PROJECTILE_KEYS`, in their order.
PROJECTILE_FIELDS = ("mass", "diameter", "length", "crh", "density", "yield_strength")
#: Columns of ``data/shots.csv`` that define a shot's target (SI units): density, strength.
TARGET_KEYS = ["target_density_kg_m3", "target_strength_Pa"]
#: Flags of ``data/shots.csv`` that question the measured depth itself (not only its source).
DEPTH_FLAGS = ("suspicious", "depth_saturation")


def shot_projectile(row) -> Projectile:
    """The :class:`~replicate.Projectile` of one shot (a row of ``data.load("shots")``).

    Raises ``ValueError`` naming the column if a value is missing, and (from
    :class:`~replicate.Projectile`) if the length is shorter than the nose or the mass is not
    larger than the solid nose of the given density.
    """
    for k in PROJECTILE_KEYS:
        if pd.isna(row[k]):
            raise ValueError(f"{k} is missing")
    return Projectile(**{f: float(row[k]) for f, k in zip(PROJECTILE_FIELDS, PROJECTILE_KEYS)})


def shot_target(row, mohs: float | None = None) -> Target:
    """The :class:`~replicate.Target` of one shot with aggregate Mohs hardness ``mohs`` (1-10)."""
    return Target(*(float(row[k]) for k in TARGET_KEYS), mohs=mohs)


def depth_flagged(shots: pd.DataFrame) -> pd.Series:
    """True for each shot whose measured depth carries one of :data:`DEPTH_FLAGS`."""
    flags = shots["flags"].fillna("").astype(str).str.split(";")
    return flags.map(lambda fs: any(f in DEPTH_FLAGS for f in fs)).astype(bool)
