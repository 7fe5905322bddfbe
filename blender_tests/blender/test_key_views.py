"""hyojo.blender.key_views: a shape key read in place is the key as foreach_get reads it, read-only,
and follows the key when it changes."""
import numpy as np
import pytest

bpy = pytest.importorskip("bpy")

from hyojo.blender import key_views  # noqa: E402


def _keyed_grid():
    bpy.ops.mesh.primitive_grid_add(x_subdivisions=60, y_subdivisions=40)
    obj = bpy.context.object
    obj.shape_key_add(name="Basis")
    return obj, obj.shape_key_add(name="k")


def _read(block):
    co = np.empty(3 * len(block.data), np.float32)
    block.data.foreach_get("co", co)
    return co.reshape(-1, 3)


def test_the_view_is_the_key_read_only(scene):
    obj, block = _keyed_grid()
    moved = _read(block) + np.random.default_rng(0).random((len(block.data), 3)).astype(np.float32)
    block.data.foreach_set("co", moved.ravel())
    view = key_views.key_view(block)
    assert view is not None and view.shape == (len(obj.data.vertices), 3)
    np.testing.assert_array_equal(view, moved)
    assert not view.flags.writeable
    with pytest.raises(ValueError):
        view[0, 0] = 1.0


def test_a_fresh_view_sees_a_write_to_one_point(scene):
    obj, block = _keyed_grid()
    block.data[17].co = (1.5, -2.0, 3.25)
    np.testing.assert_array_equal(key_views.key_view(block)[17], [1.5, -2.0, 3.25])
    np.testing.assert_array_equal(key_views.key_view(block), _read(block))
