"""The exact segment test against a sampling oracle (hypothesis): a valid segment has no invalid
point, and a segment with an invalid point is invalid. Sampling can only miss collisions, never
invent them, so both directions are necessary conditions the exact test must satisfy."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

import freefloat as ff

WORLD = ff.World(
    bounds=((0, 0), (20, 20)),
    obstacles=[
        ff.Circle(center=(5, 5), radius=2),
        ff.Rect(min=(12, 3), max=(16, 8)),
        ff.RotatedRect(center=(6, 14), half_extents=(3, 1), angle_rad=0.7),
        ff.Polygon(vertices=[(12, 12), (18, 13), (15, 18)]),
    ],
)

coord = st.floats(min_value=0.0, max_value=20.0, allow_nan=False)


@settings(max_examples=300, deadline=None)
@given(coord, coord, coord, coord)
def test_exact_segment_test_agrees_with_sampling(ax: float, ay: float, bx: float, by: float) -> None:
    a, b = np.array([ax, ay]), np.array([bx, by])
    samples = [a + t * (b - a) for t in np.linspace(0.0, 1.0, 201)]
    any_invalid = not all(WORLD.is_point_valid(p) for p in samples)
    valid = WORLD.is_segment_valid(a, b)
    if valid:
        assert not any_invalid
    if any_invalid:
        assert not valid


@settings(max_examples=200, deadline=None)
@given(coord, coord)
def test_clearance_sign_matches_point_validity(x: float, y: float) -> None:
    c = WORLD.clearance((x, y))
    if c > 1e-9:
        assert WORLD.is_point_valid((x, y))
    if c < -1e-9:
        assert not WORLD.is_point_valid((x, y))


def test_clearance_at_a_disc_centre_is_minus_its_radius() -> None:
    # Found by the property above: the projection onto a disc is undefined at its centre, and the
    # NaN it gave was dropped by `min`, so the centre of a 2 m disc reported +6.34 m clearance.
    assert WORLD.clearance((5.0, 5.0)) == -2.0
    assert not WORLD.is_point_valid((5.0, 5.0))
