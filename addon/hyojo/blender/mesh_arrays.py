"""Mesh data <-> numpy through foreach_get/foreach_set (no per-vertex Python)."""
import numpy as np


def vertex_positions(mesh):
    co = np.empty(3 * len(mesh.vertices), np.float32)
    mesh.vertices.foreach_get("co", co)
    return co.reshape(-1, 3)


def polygons(mesh):
    """(face_offsets, face_indices) int32, as the core takes them."""
    starts = np.empty(len(mesh.polygons), np.int32)
    totals = np.empty(len(mesh.polygons), np.int32)
    mesh.polygons.foreach_get("loop_start", starts)
    mesh.polygons.foreach_get("loop_total", totals)
    loops = np.empty(len(mesh.loops), np.int32)
    mesh.loops.foreach_get("vertex_index", loops)
    order = np.argsort(starts, kind="stable")
    offsets = np.concatenate([[0], np.cumsum(totals[order])]).astype(np.int32)
    indices = np.concatenate([loops[s:s + t] for s, t in zip(starts[order], totals[order])]) if len(order) else loops
    return offsets, indices.astype(np.int32)


def new_mesh(name, vertices, face_offsets, face_indices, colors=None):
    """A Blender mesh from core arrays (vertex colours as a point colour attribute when given)."""
    import bpy
    mesh = bpy.data.meshes.new(name)
    mesh.vertices.add(len(vertices))
    mesh.vertices.foreach_set("co", np.ascontiguousarray(vertices, np.float32).ravel())
    counts = np.diff(face_offsets)
    mesh.loops.add(len(face_indices))
    mesh.loops.foreach_set("vertex_index", np.asarray(face_indices, np.int32))
    mesh.polygons.add(len(counts))
    mesh.polygons.foreach_set("loop_start", np.asarray(face_offsets[:-1], np.int32))
    mesh.polygons.foreach_set("loop_total", counts.astype(np.int32))
    if colors is not None:
        attribute = mesh.color_attributes.new("Col", "FLOAT_COLOR", "POINT")
        rgba = np.ones((len(vertices), 4), np.float32)
        rgba[:, :3] = colors
        attribute.data.foreach_set("color", rgba.ravel())
    mesh.update()
    mesh.polygons.foreach_set("use_smooth", np.ones(len(counts), bool))
    return mesh
