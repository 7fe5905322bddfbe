"""hyojo.core.fit.mirror_plane without Blender: the face's middle landmarks moved straight onto a
tilted mirror plane, the twins left where they are."""
import numpy as np
import pytest

from hyojo.core.fit.landmark_names import MIDLINE, TWINS
from hyojo.core.fit.mirror_plane import midline_on_plane


def test_midline_landmarks_go_straight_onto_the_plane_and_twins_stay():
    rng = np.random.default_rng(3)
    centre, normal = np.array([4.0, -2.0, 7.0]), np.array([0.6, 0.0, 0.8])   # a unit normal, tilted
    landmarks = {name: (centre + rng.normal(size=3) * 5.0).tolist() for name in list(MIDLINE) + list(TWINS)}
    held = midline_on_plane(landmarks, centre, 3.0 * normal)   # the normal's length does not matter
    assert set(MIDLINE) == {"glabella", "lm30", "subnasale", "lm51", "lm57", "lm08"}
    for name in MIDLINE:
        before, after = np.array(landmarks[name]), np.array(held[name])
        assert abs((after - centre) @ normal) < 1e-9
        # Straight onto it: what moved is along the normal, by the landmark's distance to the plane.
        assert np.allclose(np.cross(after - before, normal), 0.0, atol=1e-9)
        assert np.linalg.norm(after - before) == pytest.approx(abs((before - centre) @ normal))
    for name in TWINS:
        assert held[name] == landmarks[name]


def test_a_plane_without_a_normal_is_refused():
    with pytest.raises(ValueError, match="normal is zero"):
        midline_on_plane({"lm30": [1.0, 2.0, 3.0]}, [0.0, 0.0, 0.0], [0.0, 0.0, 0.0])
