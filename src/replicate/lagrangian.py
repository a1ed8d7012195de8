"""Former home of the paper scheme, kept so that existing imports work: see
:mod:`replicate.schemes.paper`."""

from .schemes.paper import (
    COLLAPSED,
    Contour,
    axial_force,
    breakdown,
    frustum_volume,
    node_angles,
    node_directions,
    run,
    segment_angle,
)

__all__ = [
    "COLLAPSED",
    "Contour",
    "axial_force",
    "breakdown",
    "frustum_volume",
    "node_angles",
    "node_directions",
    "run",
    "segment_angle",
]
