"""The face pack's blink (eyeBlink_L + eyeBlink_R) as a displacement of a model's template, so it
can be carried onto a face like the learnt expressions; None when the template is not the pack's."""
import numpy as np

BLINK_SHAPES = ("eyeBlink_L", "eyeBlink_R")


def blink_displacement(pack, template_vertices):
    """(V, 3) both lids closed, in the template's frame and units (a similarity fit of the pack's
    skin to the template), or None when the template is not in the pack's skin topology."""
    from .fit.face_fit import similarity_fit
    skin = pack.skin_vertex_count
    if len(template_vertices) != skin:
        return None
    delta = sum(pack.expression_deltas[pack.expression_index(name)][:skin].astype(np.float64)
                for name in BLINK_SHAPES)
    s, r, _t = similarity_fit(pack.vertices[:skin], template_vertices)
    return (s * delta @ np.asarray(r).T).astype(np.float32)
