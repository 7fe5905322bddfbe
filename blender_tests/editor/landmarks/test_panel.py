"""The Landmarks panel's reference picture: shipped with the add-on, a PNG small enough to draw in
the sidebar, loaded through bpy.utils.previews."""
import os

import pytest

PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"


def test_the_reference_picture_is_a_small_png():
    pytest.importorskip("bpy")
    from hyojo.editor.landmarks.panel import PICTURE
    with open(PICTURE, "rb") as f:
        header = f.read(24)
    assert header[:8] == PNG_SIGNATURE
    width, height = int.from_bytes(header[16:20], "big"), int.from_bytes(header[20:24], "big")
    assert (width, height) == (256, 300) and os.path.getsize(PICTURE) < 200_000


def test_the_picture_loads_as_a_preview():
    pytest.importorskip("bpy")
    from hyojo.editor.landmarks.panel import _previews, reference_icon, release_previews
    reference_icon()
    assert "reference" in _previews["collection"]
    release_previews()
    assert "collection" not in _previews
