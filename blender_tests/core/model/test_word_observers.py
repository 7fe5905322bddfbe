"""The word observers: DTW by anti-diagonals, the lip reader's mouth states, and that both read
real shapes back and are misled by swapped vowels."""
import numpy as np

from hyojo.core.expressions import LEARNT_EXPRESSIONS
from hyojo.core.model.evaluation import face_region
from hyojo.core.model.word_observers import (OBSERVERS, PAPER_WORDS, REST_STATE, LipReader, dtw_distance,
                                             observe_words, word_conditions, word_tracks)


def _dtw_by_cells(a, b):
    cost = np.sqrt(((a[:, None, :] - b[None, :, :]) ** 2).sum(axis=2))
    acc = np.full((len(a) + 1, len(b) + 1), np.inf)
    acc[0, 0] = 0.0
    for i in range(1, len(a) + 1):
        for j in range(1, len(b) + 1):
            acc[i, j] = cost[i - 1, j - 1] + min(acc[i - 1, j], acc[i, j - 1], acc[i - 1, j - 1])
    return acc[-1, -1] / (len(a) + len(b))


def test_dtw_by_anti_diagonals_equals_the_cell_by_cell_recurrence():
    rng = np.random.default_rng(3)
    for n, m in ((1, 1), (5, 9), (17, 4), (12, 12)):
        a, b = rng.normal(size=(n, 3)), rng.normal(size=(m, 3))
        assert np.isclose(dtw_distance(a, b), _dtw_by_cells(a, b))
    assert dtw_distance(a, a) == 0.0


def _subject_shapes(db, subject=0):
    region = face_region(db)
    neutral = db.neutrals[subject]
    return np.stack([(db.expression_mesh(db.subjects[subject], e) - neutral)[region].ravel()
                     for e in LEARNT_EXPRESSIONS])


def test_lip_reader_reads_vowels_and_closures_of_real_shapes(sample_db):
    real = _subject_shapes(sample_db)
    reader = LipReader(real)
    tracks = dict(zip(PAPER_WORDS, word_tracks()))
    states, _ = reader.read(tracks["ウミガメ"] @ real)
    assert states[0] == states[-1] == REST_STATE
    said = "".join(states)
    # u, the lips closed for ミ, then i, a, closed for メ, e
    assert said.index("u") < said.index(REST_STATE, 1) < said.index("i") < said.rindex("a") < said.rindex("e")
    assert said.count(REST_STATE) >= 4
    # fast speech still shows every vowel of 大学 (a i a u)
    fast = dict(zip(PAPER_WORDS, word_tracks(rate=word_conditions()["fast"][0])))
    states, _ = reader.read(fast["大学"] @ real)
    assert {"a", "i", "u"} <= set(states)


def _confusions(tracks):
    n = len(PAPER_WORDS)
    return {o.name: {c: np.zeros((n, n), int) for c in tracks} for o in OBSERVERS}


def test_both_observers_read_real_shapes_back_and_swapped_vowels_mislead_the_lip_reader(sample_db):
    real = _subject_shapes(sample_db, 1)
    tracks = {"default": word_tracks()}
    confusions = _confusions(tracks)
    observe_words(real, real, tracks, confusions)
    for observer in confusions:
        assert np.trace(confusions[observer]["default"]) == len(PAPER_WORDS)
    swapped = real.copy()
    a, o = LEARNT_EXPRESSIONS.index("a"), LEARNT_EXPRESSIONS.index("o")
    swapped[[a, o]] = swapped[[o, a]]
    # With the references for a and o swapped, the reader sees o where the clip says a (大学 has
    # no o), so the words it picks are wrong wherever that matters.
    states, _ = LipReader(swapped).read(tracks["default"][PAPER_WORDS.index("大学")] @ real)
    assert "o" in states
    confusions = _confusions(tracks)
    observe_words(real, swapped, tracks, confusions)
    assert np.trace(confusions["lip_reading"]["default"]) < len(PAPER_WORDS)
