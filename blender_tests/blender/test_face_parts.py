"""hyojo.blender.face_parts on a face in the face pack's topology with the model's keys: one
parts object, its keys driven by the face's without Python, the lower teeth never through the
lips, the irises not hidden by the corneas; a mesh of another topology gets none."""
import numpy as np
import pytest

bpy = pytest.importorskip("bpy")


@pytest.fixture(scope="module")
def pack():
    from hyojo.core.face_pack import load_face_pack
    return load_face_pack()

from blender_scene import key_positions  # noqa: E402

FORWARD = np.array([0.0, 0.0, 1.0])  # the pack's frame, which the face's mesh coordinates are in


@pytest.fixture(scope="module")
def parts(keyed_face, pack):
    from hyojo.blender import face_parts
    return face_parts.add_face_parts(keyed_face, pack)


def evaluated_positions(obj):
    depsgraph = bpy.context.evaluated_depsgraph_get()
    mesh = obj.evaluated_get(depsgraph).to_mesh()
    co = np.empty(3 * len(mesh.vertices), np.float32)
    mesh.vertices.foreach_get("co", co)
    obj.evaluated_get(depsgraph).to_mesh_clear()
    return co.reshape(-1, 3)


def triangles(offsets, indices):
    """Fan triangles (T, 3) of polygons (offsets, indices)."""
    counts = np.diff(offsets)
    polygon = np.repeat(np.arange(len(counts)), counts - 2)
    k = np.arange(len(polygon)) - np.repeat(np.cumsum(counts - 2) - (counts - 2), counts - 2)
    start = offsets[:-1][polygon]
    return np.stack([indices[start], indices[start + k + 1], indices[start + k + 2]], 1)


def face_region_triangles(pack):
    """The skin's face-region triangles: the outer face, without the mouth's inside or the head."""
    first, end = pack.regions["face"]
    tris = triangles(*pack.skin_faces())
    return tris[(tris < end).all(1) & (tris >= first).all(1)]


def points_in_front_of_skin(skin, tris, points, forward=FORWARD):
    """How many `points` lie in front of the outer skin (`tris`: the face, not the mouth's inside),
    seen along `forward` (+z, towards the camera): nothing of the skin ahead of the point, a
    forward-facing triangle behind it. A tooth there shows over the lips, not through the mouth."""
    low, high = points[:, :2].min(0), points[:, :2].max(0)
    corners = skin[tris][..., :2]
    tris = tris[((corners.max(1) >= low) & (corners.min(1) <= high)).all(1)]  # only those over the points
    a, b, c = skin[tris[:, 0]], skin[tris[:, 1]], skin[tris[:, 2]]
    facing = np.cross(b - a, c - a) @ forward > 0
    # Barycentric coordinates of each point in each triangle's xy projection.
    v0, v1 = (b - a)[:, :2], (c - a)[:, :2]
    d = points[:, None, :2] - a[None, :, :2]
    det = v0[:, 0] * v1[:, 1] - v0[:, 1] * v1[:, 0]
    ok = np.abs(det) > 1e-12
    u = (d[..., 0] * v1[:, 1] - d[..., 1] * v1[:, 0]) / np.where(ok, det, 1)
    v = (v0[:, 0] * d[..., 1] - v0[:, 1] * d[..., 0]) / np.where(ok, det, 1)
    over = ok & (u >= 0) & (v >= 0) & (u + v <= 1)
    depth = a[:, 2] + u * (b - a)[:, 2] + v * (c - a)[:, 2]
    ahead = (over & (depth > points[:, None, 2])).any(1)
    behind = (over & (depth <= points[:, None, 2]) & facing).any(1)
    return int((behind & ~ahead).sum())


def margin_behind_lips(skin, tris, points, step=0.05, limit=3.0):
    """How far (cm) `points` can move towards the camera before one shows in front of the skin."""
    for push in np.arange(0.0, limit + step, step):
        if points_in_front_of_skin(skin, tris, points + push * FORWARD):
            return push
    return np.inf


def crowns(points, region):
    """The visible part of the teeth: the lower teeth's upper 45%, the upper teeth's lower 45% (the
    rest are roots, in the gums)."""
    y = points[:, 1]
    low, high = y.min(), y.max()
    return y > low + 0.55 * (high - low) if region == "teeth_lower" else y < high - 0.55 * (high - low)


def test_one_parts_object_child_of_the_face_reused_on_a_rerun(keyed_face, parts, pack):
    from hyojo.blender import face_parts
    again = face_parts.add_face_parts(keyed_face, pack)
    assert again == parts and parts.parent == keyed_face and parts.name == "face eyes and teeth"
    assert [o for o in bpy.data.objects if o.get(face_parts.OWNER)] == [parts]
    assert len(parts.data.vertices) == pack.vertex_count - pack.skin_vertex_count
    assert [m.name for m in parts.data.materials] == ["Hyojo eye socket", "Hyojo sclera", "Hyojo iris", "Hyojo teeth",
                                                      "Hyojo gums and tongue"]
    slots = np.empty(len(parts.data.polygons), np.int32)
    parts.data.polygons.foreach_get("material_index", slots)
    assert set(slots) == set(range(5))


def test_every_expression_key_has_a_driven_parts_key_without_python(keyed_face, parts):
    from hyojo.blender.shape_keys import hyojo_key_names
    names = hyojo_key_names(keyed_face)
    assert len(names) == 8 and hyojo_key_names(parts) == names   # seven expressions and the blink
    drivers = {d.data_path: d.driver for d in parts.data.shape_keys.animation_data.drivers}
    for name in names:
        driver = drivers['key_blocks["%s"].value' % name]
        assert driver.type == "AVERAGE" and driver.is_valid
        (variable,) = driver.variables
        assert variable.type == "SINGLE_PROP" and variable.targets[0].id == keyed_face.data.shape_keys


def test_the_face_key_moves_the_lower_teeth_with_the_jaw(keyed_face, parts):
    upper, lower = parts_range(parts, "teeth_upper"), parts_range(parts, "teeth_lower")
    rest = evaluated_positions(parts)
    keyed_face.data.shape_keys.key_blocks["a"].value = 1.0
    try:
        open_mouth = evaluated_positions(parts)
    finally:
        keyed_face.data.shape_keys.key_blocks["a"].value = 0.0
    drop = (rest[lower] - open_mouth[lower])[:, 1].mean()   # y is up
    still = np.abs(rest[upper] - open_mouth[upper]).max()
    assert drop > 0.3 and still < 0.5 * drop, (drop, still)  # cm: the jaw opens, the skull stays


def parts_range(parts, region):
    from hyojo.core.face_pack import load_face_pack
    pack = load_face_pack()
    first, end = pack.regions[region]
    return slice(first - pack.skin_vertex_count, end - pack.skin_vertex_count)


# In the open smile the upper lip rises off the upper teeth: only the lower teeth are checked there.
@pytest.mark.parametrize("key, regions", [("a", ("teeth_lower", "teeth_upper")), ("o", ("teeth_lower", "teeth_upper")),
                                          ("e", ("teeth_lower", "teeth_upper")), ("smile_open", ("teeth_lower",))])
def test_the_teeth_never_come_through_the_lips(keyed_face, parts, pack, key, regions):
    tris = face_region_triangles(pack)
    skin = key_positions(keyed_face, key).astype(np.float64)
    rest = key_positions(parts, "Basis")
    moved = key_positions(parts, key).astype(np.float64)
    for region in regions:
        teeth = moved[parts_range(parts, region)][crowns(rest[parts_range(parts, region)], region)]
        margin = margin_behind_lips(skin, tris, teeth)
        # Behind the lips by a millimetre at least, and the measure finds the lips (it can fail).
        assert 0.1 <= margin < 3.0, (region, margin)


def points_with_no_skin_ahead(skin, tris, points, forward=FORWARD):
    """How many `points` no skin triangle covers from the front (seen along `forward`)."""
    a, b, c = skin[tris[:, 0]], skin[tris[:, 1]], skin[tris[:, 2]]
    v0, v1 = (b - a)[:, :2], (c - a)[:, :2]
    det = v0[:, 0] * v1[:, 1] - v0[:, 1] * v1[:, 0]
    ok = np.abs(det) > 1e-12
    covered = np.zeros(len(points), bool)
    for start in range(0, len(points), 256):  # (points x triangles) in slices, to bound memory
        p = points[start:start + 256]
        d = p[:, None, :2] - a[None, :, :2]
        u = (d[..., 0] * v1[:, 1] - d[..., 1] * v1[:, 0]) / np.where(ok, det, 1)
        v = (v0[:, 0] * d[..., 1] - v0[:, 1] * d[..., 0]) / np.where(ok, det, 1)
        depth = a[:, 2] + u * (b - a)[:, 2] + v * (c - a)[:, 2]
        covered[start:start + 256] = (ok & (u >= 0) & (v >= 0) & (u + v <= 1) & (depth > p[:, None, 2])).any(1)
    return int((~covered).sum())


# The mouth shapes that show teeth from the front: the open smile bares the upper teeth, a and e
# the lower ones too. The neutral shows none (the measure can fail both ways).
@pytest.mark.parametrize("key, region, seen", [("smile_open", "teeth_upper", True), ("a", "teeth_lower", True),
                                               ("Basis", "teeth_upper", False), ("Basis", "teeth_lower", False)])
def test_the_teeth_show_when_the_mouth_opens(keyed_face, parts, pack, key, region, seen):
    tris = face_region_triangles(pack)
    skin = key_positions(keyed_face, key).astype(np.float64)
    rest = key_positions(parts, "Basis")
    teeth = key_positions(parts, key).astype(np.float64)[parts_range(parts, region)]
    crown = teeth[crowns(rest[parts_range(parts, region)], region)]
    shown = points_with_no_skin_ahead(skin, tris, crown) / len(crown)
    assert (shown > 0.05) if seen else (shown == 0), (key, region, shown)


def test_a_strength_change_moves_the_teeth_with_it(keyed_face, parts, pack, model_path):
    """The live slider rewrites the face's key; the parts' key of the same name follows it, as a
    fresh fit of the parts to the new key would place them."""
    import hyojo.api as api
    from hyojo.core.fit.face_parts import fit_parts, parts_displacement
    model = api.load_model(model_path)
    before = key_positions(parts, "a")
    try:
        assert api.update_expression_key(keyed_face, model, "a", 0.3)
        after = key_positions(parts, "a")
        basis = key_positions(keyed_face, "Basis")
        expected = key_positions(parts, "Basis") + parts_displacement(
            pack, fit_parts(pack, basis), key_positions(keyed_face, "a") - basis)
    finally:
        api.update_expression_key(keyed_face, model, "a", 1.0)
    moved = np.abs(after - before).max()
    assert moved > 1e-3, moved  # cm (the strength changes a's face key by a few tenths of a mm)
    assert np.abs(after - expected).max() < 0.05 * moved
    assert np.abs(key_positions(parts, "a") - before).max() < 0.05 * moved  # back where it was


def test_the_iris_is_seen_through_the_open_cornea(keyed_face, parts, pack):
    from mathutils import Vector
    from mathutils.bvhtree import BVHTree
    from hyojo.blender.face_parts import PUPIL_DEGREES
    depsgraph = bpy.context.evaluated_depsgraph_get()
    parts_tree = BVHTree.FromObject(parts, depsgraph)
    skin_tree = BVHTree.FromObject(keyed_face, depsgraph)
    colours = np.empty(4 * len(parts.data.vertices), np.float32)
    parts.data.color_attributes["Hyojo parts colour"].data.foreach_get("color", colours)
    colours = colours.reshape(-1, 4)[:, :3]
    positions = evaluated_positions(parts).astype(np.float64)
    for side in ("left", "right"):
        iris = parts_range(parts, "iris_" + side)
        centre = positions[iris].mean(0)
        # Rays towards the eye from in front: on its axis (through the pupil, onto the dark inside of
        # the ball) and 18 degrees off it (the iris).
        for off_axis, dark in ((0.0, True), (np.sin(np.radians(2 * PUPIL_DEGREES)), False)):
            start = Vector(centre + 10 * FORWARD + np.array([off_axis, 0, 0]))
            hit, _normal, polygon, distance = parts_tree.ray_cast(start, Vector(-FORWARD))
            assert hit is not None, side
            assert parts.data.materials[parts.data.polygons[polygon].material_index].name == "Hyojo iris", side
            skin_hit = skin_tree.ray_cast(start, Vector(-FORWARD))
            assert skin_hit[0] is None or skin_hit[3] > distance, "the eyelids cover the %s iris" % side
            nearest = iris.start + np.argmin(np.linalg.norm(positions[iris] - np.array(hit), axis=1))
            brightness = colours[nearest].mean()
            assert (brightness < 0.05) if dark else (0.05 < brightness < 0.5), (side, off_axis, brightness)


def test_a_mesh_of_another_topology_gets_no_parts(scene, mesh_db):
    import hyojo.api as api
    from blender_scene import face_object
    obj = face_object(mesh_db, name="artist", remesh=True)
    assert api.add_face_parts(obj) is None
    assert not list(obj.children)
    why = api.parts_missing_reason(obj)
    assert "artist" in why and str(len(obj.data.vertices)) in why and "13294" in why
