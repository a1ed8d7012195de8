"""The paper's two comparison cases (section 3: case 3, quartz aggregate; case 5, limestone),
read from the data package's ``cases.csv``."""

from __future__ import annotations

from dataclasses import dataclass
from numbers import Integral
from pathlib import Path

import pandas as pd

from . import _validate as check
from . import data
from .adapters import shot_projectile, shot_target
from .forcing import Forcing
from .geometry import Projectile
from .target import Target


@dataclass(frozen=True)
class Case:
    """One of the paper's cases: the projectile, the target, the paper's forcing and its data.

    ``number`` 3 or 5; ``forcing`` the paper's rounded A, B, C; ``c0`` Eq. (1)'s constant in
    s^2/m^2; ``shots_set`` the ``set`` of ``shots.csv`` holding the case's test shots.
    """

    number: int
    label: str
    aggregate: str
    projectile: Projectile
    target: Target
    forcing: Forcing
    c0: float
    shots_set: str
    source: str

    def shots(self, data_dir: str | Path | None = None) -> pd.DataFrame:
        """The case's test shots from ``shots.csv`` (SI units, see :func:`replicate.data.load`)."""
        shots = data.load("shots", data_dir)
        return shots[shots["set"] == self.shots_set].reset_index(drop=True)


def case(number: int, data_dir: str | Path | None = None) -> Case:
    """Return the paper's case ``number`` (3 or 5) from ``cases.csv``.

    ``data_dir`` defaults to :data:`replicate.data.DATA_DIR`. ``TypeError`` if ``number`` is no
    integer, ``ValueError`` if it is no case of ``cases.csv``.
    """
    table = data.load("cases", data_dir)
    allowed = ", ".join(str(n) for n in table["case"])
    if isinstance(number, bool) or not isinstance(number, Integral):
        raise check.InputTypeError(f"case must be an integer, one of {allowed}, got {number!r:.60}")
    rows = table[table["case"] == number]
    if rows.empty:
        raise ValueError(f"case must be one of {allowed}, got {number!r}")
    row = rows.iloc[0]
    text = {key: str(row[key]) for key in ("label", "aggregate", "shots_set", "source")}
    return Case(
        number=int(row["case"]),
        projectile=shot_projectile(row),  # cases.csv names its columns like shots.csv
        target=shot_target(row, mohs=float(row["mohs"])),
        forcing=Forcing(*(float(row[f"forcing_{k}"]) for k in ("A_Pa", "B_Pa_s_m", "C_kg_m3"))),
        c0=float(row["c0_s2_m2"]),
        **text,
    )


def all_cases(data_dir: str | Path | None = None) -> list[Case]:
    """Both cases, in the order of ``cases.csv``."""
    return [case(int(n), data_dir) for n in data.load("cases", data_dir)["case"]]
