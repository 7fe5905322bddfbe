"""The built-in face pack: what it holds, that it is checked on load, and (when ../shared has
ICT-FaceKit's corpus) that it is the corpus's data within the stated loss."""
import os
import shutil
import subprocess
import zipfile

import numpy as np
import pytest

from hyojo.core.errors import HyojoError
from hyojo.core.face_pack import DEFAULT_PATH, load_face_pack

from conftest import REPO, needs_ict_corpus

MAX_PACK_MB = 12.0
MM_PER_CM = 10.0


def test_the_pack_is_small_and_holds_a_whole_face():
    pack = load_face_pack()
    assert os.path.getsize(DEFAULT_PATH) <= MAX_PACK_MB * 1e6
    assert pack.skin_vertex_count == 13294 and pack.regions["face"] == (0, 9409)
    for part in ("sclera_left", "iris_left", "sclera_right", "iris_right", "teeth_upper", "teeth_lower",
                 "gums_and_tongue"):
        first, end = pack.regions[part]
        assert pack.skin_vertex_count <= first < end <= pack.vertex_count, part
    assert pack.identity_mode_count == 60 and len(pack.expression_names) == 53
    assert {"pupil_left", "pupil_right", "glabella", "subnasale", "lm00", "lm67"} <= set(pack.landmark_names)
    assert "MIT" in pack.license and os.path.exists(os.path.join(os.path.dirname(DEFAULT_PATH),
                                                                 "LICENSE-ICT-FaceKit.txt"))


def test_a_drawn_face_moves_its_jaw_and_lower_teeth_together():
    pack = load_face_pack()
    neutral = pack.face(np.full(10, 0.5))
    open_jaw = pack.face(np.full(10, 0.5), {"jawOpen": 0.6})
    lower, upper = slice(*pack.regions["teeth_lower"]), slice(*pack.regions["teeth_upper"])
    chin = pack.landmark_names.index("lm08")
    drop = neutral[pack.landmark_vertices[chin, 0], 1] - open_jaw[pack.landmark_vertices[chin, 0], 1]
    assert drop > 1.0  # cm
    assert (neutral[lower, 1] - open_jaw[lower, 1]).mean() > 0.5
    assert np.abs(neutral[upper] - open_jaw[upper]).max() < 1e-4
    lm = pack.landmarks(neutral)
    assert lm["pupil_left"][0] > 0 > lm["pupil_right"][0]  # +x is the subject's left


def _copy(tmp_path, name="pack.npz"):
    path = tmp_path / name
    shutil.copy(DEFAULT_PATH, path)
    return path


def test_a_missing_pack_names_the_file_and_how_to_get_it_back(tmp_path):
    with pytest.raises(HyojoError, match="nothere.npz: the face pack is missing; restore it .*make-face-pack"):
        load_face_pack(tmp_path / "nothere.npz")


def test_a_truncated_pack_is_refused(tmp_path):
    path = _copy(tmp_path)
    data = path.read_bytes()
    path.write_bytes(data[: len(data) // 2])
    with pytest.raises(HyojoError, match="pack.npz: the face pack is damaged .*truncated"):
        load_face_pack(path)


def _rewrite(path, out, change):
    with np.load(path, allow_pickle=False) as data:
        arrays = {k: data[k] for k in data.files}
    change(arrays)
    with open(out, "wb") as f:
        np.savez_compressed(f, **arrays)


def test_altered_contents_fail_the_checksum(tmp_path):
    out = tmp_path / "altered.npz"

    def nudge(arrays):
        arrays["vertices"] = arrays["vertices"] + np.float32(0.01)
    _rewrite(DEFAULT_PATH, out, nudge)
    with pytest.raises(HyojoError, match="altered.npz: the face pack is damaged \\(its checksum does not match"):
        load_face_pack(out)


def test_another_version_is_refused_with_the_version(tmp_path):
    out = tmp_path / "v2.npz"
    _rewrite(DEFAULT_PATH, out, lambda a: a.update(version=np.array(2)))
    with pytest.raises(HyojoError, match="v2.npz: face pack version 2, this Hyojo reads version 1"):
        load_face_pack(out)


def test_a_zip_that_is_not_a_pack_is_refused(tmp_path):
    out = tmp_path / "other.npz"
    with open(out, "wb") as f:
        np.savez(f, neutral=np.zeros((3, 3)))
    with pytest.raises(HyojoError, match="other.npz: the face pack is damaged \\(not a Hyojo face pack\\)"):
        load_face_pack(out)
    assert zipfile.is_zipfile(out)


def test_the_pack_is_the_corpus_within_the_stated_loss():
    corpus = needs_ict_corpus()
    pack = load_face_pack()
    skin = np.load(os.path.join(corpus, "ict_face_model.npz"), allow_pickle=False)
    parts = np.load(os.path.join(corpus, "ict_face_parts.npz"), allow_pickle=False)
    s = pack.skin_vertex_count
    assert np.array_equal(pack.vertices[:s], skin["neutral"]) and np.array_equal(pack.vertices[s:], parts["neutral"])
    assert np.array_equal(pack.face_indices[:len(skin["poly_indices"])], skin["poly_indices"])
    assert list(pack.expression_names) == list(skin["expression_names"])
    assert np.array_equal(pack.landmark_vertices[:68, 0], skin["landmarks68"])
    k = pack.identity_mode_count
    modes = np.concatenate([skin["identity_modes"][:k], parts["identity_modes"][:k]], 1)
    deltas = np.concatenate([skin["expression_deltas"], parts["expression_deltas"]], 1)
    # int16 steps: at most half a step, a few thousandths of a millimetre.
    assert np.abs(pack.identity_modes - modes).max() * MM_PER_CM < 0.003
    assert np.abs(pack.expression_deltas - deltas).max() * MM_PER_CM < 0.007


def test_make_face_pack_remakes_the_committed_pack(tmp_path):
    corpus = needs_ict_corpus()
    out = tmp_path / "remade.npz"
    run = subprocess.run(["/usr/bin/python3", os.path.join(REPO, "bin", "make-face-pack"), "--corpus", corpus,
                          "--out", str(out)], capture_output=True, text=True, check=True)
    assert "60 identity modes" in run.stdout and "| random person" in run.stdout
    remade, committed = load_face_pack(out), load_face_pack()
    assert np.array_equal(remade.identity_modes, committed.identity_modes)
    assert np.array_equal(remade.expression_deltas, committed.expression_deltas)
