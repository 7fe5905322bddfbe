"""hyojo.core.fit.auto_landmarks without Blender: landmarks found on heads turned, scaled and moved
at random, in the template's topology and a subdivided one, and a warning (not landmarks taken on
trust) when the mesh is no face."""
import numpy as np
import pytest

from hyojo.core.errors import HyojoError
from hyojo.core.face_pack import load_face_pack
from hyojo.core.fit.auto_landmarks import WARN_BEND_MM, place_landmarks
from hyojo.core.sample.heads import clustered, pack_head, remeshed, subdivided
from hyojo.core.scan.units import MM_PER_UNIT

MEDIAN_MM = 3.0   # the bound on the median landmark error
# What the fit gives on these heads (0.3-0.9 mm measured, docs/addon.md): a faster search for the
# face's orientation or a shorter fit must not lose it.
MEASURED_MEDIAN_MM = 1.2


@pytest.fixture(scope="module")
def pack():
    return load_face_pack()


def errors_mm(found, head, pack):
    return np.array([np.linalg.norm(np.subtract(found[n], head.landmarks[n])) for n in head.landmarks]) \
        * MM_PER_UNIT[pack.units] / head.scale


@pytest.mark.parametrize("seed, log10_scale, kind", [(1, (-2.0, -2.0), "own"), (2, (2.0, 2.0), "subdivided")])
def test_landmarks_are_found_in_any_pose_and_size(pack, seed, log10_scale, kind):
    rng = np.random.default_rng(seed)
    head = pack_head(pack, rng.normal(size=pack.identity_mode_count), rng, log10_scale)
    if kind != "own":
        head = remeshed(head, kind)
        assert len(head.vertices) != pack.skin_vertex_count
    fit = place_landmarks(head.vertices, head.face_offsets, head.face_indices, pack)
    error = errors_mm(fit.landmarks, head, pack)
    assert set(fit.landmarks) == set(pack.landmark_names)
    print("%s head, scale 10^%g: median landmark error %.2f mm" % (kind, log10_scale[0], np.median(error)))
    assert np.median(error) < min(MEDIAN_MM, MEASURED_MEDIAN_MM), error
    assert fit.scale == pytest.approx(head.scale, rel=0.1)
    assert fit.warning is None


def test_a_mesh_that_is_no_face_gets_a_warning_with_its_number(pack):
    n, m = 30, 60
    theta, phi = np.meshgrid(np.linspace(0.1, np.pi - 0.1, n), np.linspace(0, 2 * np.pi, m, endpoint=False),
                             indexing="ij")
    ball = 12.0 * np.stack([np.sin(theta) * np.cos(phi), 1.3 * np.cos(theta), np.sin(theta) * np.sin(phi)], -1)
    i, j = np.meshgrid(np.arange(n - 1), np.arange(m), indexing="ij")
    quads = np.stack([i * m + j, i * m + (j + 1) % m, (i + 1) * m + (j + 1) % m, (i + 1) * m + j], -1).reshape(-1, 4)
    fit = place_landmarks(ball.reshape(-1, 3), np.arange(0, quads.size + 1, 4), quads.ravel(), pack)
    assert fit.bend_mm > WARN_BEND_MM
    assert fit.warning is not None and "%.1f mm" % fit.bend_mm in fit.warning


def test_bad_meshes_are_clear_errors(pack):
    with pytest.raises(HyojoError, match="at least 4 finite vertices"):
        place_landmarks(np.zeros((3, 3)), [0, 3], [0, 1, 2], pack)
    flat = np.zeros((10, 3))
    with pytest.raises(HyojoError, match="no area"):
        place_landmarks(flat, [0, 3], [0, 1, 2], pack)


def test_remeshing_keeps_the_surface_and_changes_the_topology(pack):
    offsets, indices = pack.skin_faces()
    skin = pack.vertices[:pack.skin_vertex_count]
    dense = subdivided(skin, offsets, indices)
    coarse = clustered(skin, offsets, indices, 5000)
    assert len(dense[0]) > 3 * len(skin) and len(dense[1]) - 1 > 100000
    assert abs(len(coarse[0]) - 5000) < 500
    for vertices, _, _ in (dense, coarse):
        assert np.allclose(vertices.min(0), skin.min(0), atol=0.5) and np.allclose(vertices.max(0), skin.max(0), atol=0.5)
