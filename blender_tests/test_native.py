"""hyojo.native inside real Blender: the compiled module loads, builds a model and generates as
numpy says."""
import numpy as np
import pytest

bpy = pytest.importorskip("bpy")


def test_runs_inside_blender():
    assert bpy.app.version >= (3, 4, 0)
    from hyojo import native
    assert native.load().abi_tag == "%d.%d" % __import__("sys").version_info[:2]


def test_model_in_blender_matches_eq3(mesh_db):
    from hyojo.core.model.model import build_model
    model = build_model(mesh_db.without(["s011"]), method="linear")
    neutral = mesh_db.expression_mesh("s011", "neutral")
    info = model._m.transfer_info("a")
    # Eq. 3 by hand with numpy: X = X_neutral + S-bar + sum_k f_k U_k, f = f-bar + q delta w.
    f = info["centroid"] + 1.0 * info["delta"] * info["direction"]
    expected = neutral + model.mean_displacement + np.tensordot(f, model.basis, 1)
    np.testing.assert_allclose(model.generate(neutral, "a", 1.0), expected, atol=1e-4)

    # The result goes onto a real mesh as a shape key through foreach_set.
    mesh = bpy.data.meshes.new("hyojo_test")
    mesh.vertices.add(model.vertex_count)
    mesh.vertices.foreach_set("co", neutral.ravel())
    obj = bpy.data.objects.new("hyojo_test", mesh)
    obj.shape_key_add(name="Basis")
    key = obj.shape_key_add(name="a")
    key.data.foreach_set("co", model.generate(neutral, "a").ravel())
    back = np.empty(3 * model.vertex_count, np.float32)
    key.data.foreach_get("co", back)
    np.testing.assert_allclose(back.reshape(-1, 3), expected, atol=1e-4)
    bpy.data.objects.remove(obj)
    bpy.data.meshes.remove(mesh)
