"""hyojo.core.model.model on real ICT-derived faces (the face pack's sample database): held-out subjects get recognisable, accurate
expressions; models save, load and refuse damaged files."""
import numpy as np
import pytest

from hyojo import cli
from hyojo.core.errors import HyojoError
from hyojo.core.expressions import LEARNT_EXPRESSIONS
from hyojo.core.model.model import Model, build_model

HELD_OUT = ["s010", "s011"]


@pytest.fixture(scope="module", params=["rbf", "linear", "lda"])
def held_out_model(request, mesh_db):
    return build_model(mesh_db.without(HELD_OUT), method=request.param)


def test_held_out_expressions_are_recognised_and_nearest_to_the_truth(held_out_model, mesh_db):
    model = held_out_model
    nearest_wrong = []
    for subject in HELD_OUT:
        neutral = mesh_db.expression_mesh(subject, "neutral")
        truth = {e: mesh_db.expression_mesh(subject, e) for e in LEARNT_EXPRESSIONS}
        for expression in LEARNT_EXPRESSIONS:
            generated = model.generate(neutral, expression, strength=1.0)
            probabilities = model.classify(neutral, generated)
            assert max(probabilities, key=probabilities.get) == expression, (model.method, subject, probabilities)
            distances = {e: float(np.linalg.norm(generated - t)) for e, t in truth.items()}
            if min(distances, key=distances.get) != expression:
                nearest_wrong.append((subject, expression, distances))
    # People articulate differently (a wide-open "a" can lie nearer the average "e" than the average
    # "a"), so the generated shape is the subject's own expression's nearest for all but one.
    assert len(nearest_wrong) <= 1, (model.method, nearest_wrong)


def test_real_held_out_expressions_are_classified(held_out_model, mesh_db):
    correct = 0
    for subject in HELD_OUT:
        neutral = mesh_db.expression_mesh(subject, "neutral")
        for expression in LEARNT_EXPRESSIONS:
            p = held_out_model.classify(neutral, mesh_db.expression_mesh(subject, expression))
            correct += max(p, key=p.get) == expression
    assert correct >= 0.85 * len(HELD_OUT) * len(LEARNT_EXPRESSIONS)


def test_transfer_vectors_point_from_the_other_expressions_toward_their_own(held_out_model):
    info = {e: held_out_model._m.transfer_info(e) for e in LEARNT_EXPRESSIONS}
    for expression in LEARNT_EXPRESSIONS:
        others = np.mean([info[e]["centroid"] for e in LEARNT_EXPRESSIONS if e != expression], axis=0)
        toward = info[expression]["centroid"] - others
        cosine = info[expression]["direction"] @ toward / np.linalg.norm(toward)
        assert cosine > 0.0, (held_out_model.method, expression, cosine)
        # Strength q moves the shape along it: further from the other expressions' mean.
        d = [np.linalg.norm(info[expression]["centroid"] + held_out_model._m.transfer_offset(expression, q) - others)
             for q in (0.0, 1.0, 2.0)]
        assert d[0] < d[1] < d[2], (held_out_model.method, expression, d)


def test_sequence_and_transition_endpoints(held_out_model, mesh_db):
    neutral = mesh_db.expression_mesh("s010", "neutral")
    frames = held_out_model.sequence(neutral, "a", 1.0, frames=12)
    assert frames.shape == (13, mesh_db.vertex_count, 3)
    assert np.array_equal(frames[0], neutral)
    np.testing.assert_allclose(frames[-1], held_out_model.generate(neutral, "a", 1.0), atol=1e-4)
    # The sigmoid is slow at the ends, fast in the middle.
    steps = np.linalg.norm((frames[1:] - frames[:-1]).reshape(12, -1), axis=1)
    assert steps[0] < steps[6] and steps[-1] < steps[6]
    chain = held_out_model.transition(neutral, "a", "i", frames=6)
    np.testing.assert_allclose(chain[0], held_out_model.generate(neutral, "a"), atol=1e-4)
    np.testing.assert_allclose(chain[-1], held_out_model.generate(neutral, "i"), atol=1e-4)


def test_save_load_round_trip(tmp_path, held_out_model, mesh_db):
    path = tmp_path / "m.hyojo"
    held_out_model.save(path)
    back = Model.load(path)
    assert back.info() == held_out_model.info()
    neutral = mesh_db.expression_mesh("s011", "neutral")
    for e in LEARNT_EXPRESSIONS:
        assert np.array_equal(back.generate(neutral, e, 1.5), held_out_model.generate(neutral, e, 1.5))
    assert back.landmarks.keys() == held_out_model.landmarks.keys() and "glabella" in back.landmarks


def test_views_share_model_memory(held_out_model):
    # Each access views the model's own buffer: two accesses overlap, which no copy would.
    for name in ("basis", "mean_displacement", "template_vertices"):
        first, second = getattr(held_out_model, name), getattr(held_out_model, name)
        assert not first.flags.owndata and np.shares_memory(first, second), name
    basis = held_out_model.basis
    if basis.flags.writeable:  # and what is written through one view, the next one sees
        kept = float(basis[0, 0, 0])
        try:
            basis[0, 0, 0] = kept + 1.0
            assert held_out_model.basis[0, 0, 0] == np.float32(kept + 1.0)
        finally:
            basis[0, 0, 0] = kept
    assert basis.shape[1:] == (held_out_model.vertex_count, 3)
    flat = basis.reshape(len(basis), -1)
    np.testing.assert_allclose(flat @ flat.T, np.eye(len(basis)), atol=1e-4)


def test_damaged_model_file(tmp_path, held_out_model, capsys):
    out = tmp_path / "model.hyojo"
    held_out_model.save(out)
    data = bytearray(out.read_bytes())
    data[len(data) // 2] ^= 0xFF
    bad = tmp_path / "bad.hyojo"
    bad.write_bytes(bytes(data))
    assert cli.main(["info", "--model", str(bad)]) == 1
    assert "bad.hyojo" in capsys.readouterr().err
    bad.write_bytes(out.read_bytes()[:1000])
    assert cli.main(["info", "--model", str(bad)]) == 1
    assert "truncated" in capsys.readouterr().err
    with pytest.raises(HyojoError, match="not a Hyojo model"):
        (tmp_path / "fake.hyojo").write_bytes(b"import os; os.system('echo pwned')\n")
        Model.load(tmp_path / "fake.hyojo")


def test_wrong_inputs_are_named(held_out_model):
    with pytest.raises(HyojoError, match="vertices"):
        held_out_model.generate(np.zeros((10, 3), np.float32), "a")
    with pytest.raises(HyojoError, match="unknown expression 'laugh'"):
        held_out_model.displacement("laugh")
    with pytest.raises(HyojoError, match="frames"):
        held_out_model.sequence(np.zeros((held_out_model.vertex_count, 3)), "a", frames=0)


def test_pca_variances_match_a_float64_svd(mesh_db):
    """The snapshot PCA (float32 Gram, one tridiagonal reduction, the kept vectors lifted) against a
    float64 SVD of the same centred displacements: variances within 1e-4 (relative, first 10
    components), the total within 1e-4, those components orthonormal and along the SVD's directions."""
    from hyojo import native
    n, v = len(mesh_db.expressions), mesh_db.vertex_count
    x = (mesh_db.expressions - mesh_db.neutrals[mesh_db.subject_of]).reshape(n, 3 * v).astype(np.float32)
    pca = native.load().fit_pca(x, 0, 1.0)
    centred = x.astype(np.float64) - x.astype(np.float64).mean(axis=0)
    _, s, vt = np.linalg.svd(centred, full_matrices=False)
    exact = s ** 2 / (n - 1)
    k = 10
    np.testing.assert_allclose(pca["variances"][:k], exact[:k], rtol=1e-4)
    assert abs(pca["total_variance"] - exact.sum()) < 1e-4 * exact.sum()
    np.testing.assert_allclose(pca["mean"], x.astype(np.float64).mean(axis=0), atol=1e-5)
    basis = pca["basis"][:k].astype(np.float64)   # the smallest components are float rounding's
    np.testing.assert_allclose(basis @ basis.T, np.eye(k), atol=1e-4)
    np.testing.assert_allclose(np.abs(np.sum(basis[:k] * vt[:k], axis=1)), 1.0, atol=1e-4)
