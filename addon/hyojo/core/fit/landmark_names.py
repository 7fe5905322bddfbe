"""The landmarks an artist sees: the paper's four frame points and ten more, named for people
(the face pack numbers them as Multi-PIE does: lm36 is the right eye's outer corner), with each
one's mirror twin. Left and right are the character's own, as in the face pack."""
from .face_fit import FRAME_LANDMARKS

# name -> what the artist reads; in the order the panel lists them (top of the face down).
LABELS = {
    "glabella": "Between the brows",
    "pupil_right": "Pupil, right",
    "pupil_left": "Pupil, left",
    "lm36": "Eye outer corner, right",
    "lm39": "Eye inner corner, right",
    "lm42": "Eye inner corner, left",
    "lm45": "Eye outer corner, left",
    "lm30": "Nose tip",
    "subnasale": "Below the nose",
    "lm48": "Mouth corner, right",
    "lm54": "Mouth corner, left",
    "lm51": "Upper lip, middle",
    "lm57": "Lower lip, middle",
    "lm08": "Chin",
}
PLACED_LANDMARKS = tuple(LABELS)
assert set(FRAME_LANDMARKS) <= set(PLACED_LANDMARKS)
_PAIRS = (("pupil_right", "pupil_left"), ("lm36", "lm45"), ("lm39", "lm42"), ("lm48", "lm54"))
TWINS = {**dict(_PAIRS), **{b: a for a, b in _PAIRS}}
# Those without a twin lie on the face's mirror plane (the brows' middle, the nose, the lips' and
# the chin's middle).
MIDLINE = tuple(name for name in PLACED_LANDMARKS if name not in TWINS)
PUPILS = ("pupil_right", "pupil_left")
# Each pupil's eye corners: where a pupil goes when the mesh has no eyeball (an open socket).
EYE_CORNERS = {"pupil_right": ("lm36", "lm39"), "pupil_left": ("lm42", "lm45")}


def label(name):
    """The name an artist reads for landmark `name` (the name itself for one not in LABELS)."""
    return LABELS.get(name, name)
