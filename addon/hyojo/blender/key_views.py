"""A shape key's coordinates as a read-only numpy view of Blender's own array, without a copy.

Blender reads a key's points one at a time through foreach_get (about as slowly as foreach_set
writes them: 1.2 ms for 26.5k points), but a mesh's key keeps its points as one packed array of
float triples, and each point's as_pointer() is its address in it. Where the addresses of the
first, second and last points say the array is packed (12 bytes apart, all N in one span) and the
first and last values read through the view are the points' own, the view is that array; else
(another layout in some Blender version) None, and callers read the key with foreach_get.

A view is only good until the key next changes (a key added or removed, edit mode): use it at
once, never keep it.
"""
import ctypes

import numpy as np

_POINT_BYTES = 3 * ctypes.sizeof(ctypes.c_float)


def key_view(block):
    """(N, 3) float32 read-only view of the key block's coordinates, or None (see above)."""
    data = block.data
    n = len(data)
    if n == 0:
        return None
    first = data[0]
    start = first.as_pointer()
    if n > 1 and (data[1].as_pointer() - start != _POINT_BYTES or
                  data[n - 1].as_pointer() - start != (n - 1) * _POINT_BYTES):
        return None
    view = np.frombuffer((ctypes.c_float * (3 * n)).from_address(start), np.float32).reshape(n, 3)
    if tuple(view[0]) != tuple(first.co) or tuple(view[-1]) != tuple(data[n - 1].co):
        return None
    view.flags.writeable = False
    return view
