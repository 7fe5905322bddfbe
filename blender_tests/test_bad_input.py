"""The bad-input catalogue (docs/bad-input.md): each row's input is built here, given to the command
or function the row names, and must give that one-line message with the row's exit code, no
traceback, and no output file. The table in the docs is checked against these rows."""
import contextlib
import io
import json
import os
import re
import struct
import subprocess
import sys

import pytest

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DOC = os.path.join(REPO, "docs", "bad-input.md")
HYOJO = os.path.join(REPO, "bin", "hyojo")
USAGE, DATA = 2, 1

# ---- .hyojo files written wrong on purpose (valid checksum, inconsistent arrays) ----
MAGIC = b"HYOJOMDL"
TYPES = {1: ("f", 4), 2: ("d", 8), 3: ("i", 4), 4: ("s", 1)}


def fnv1a64(data):
    """The model file's checksum (archive.hpp: FNV-1a 64 with the file format's offset basis)."""
    h = 1469598103934665603
    for b in data:
        h = ((h ^ b) * 1099511628211) & 0xFFFFFFFFFFFFFFFF
    return h


def read_records(data):
    """{name: [type, shape, payload]} of a model file, in file order."""
    length = struct.unpack_from("<Q", data, 16)[0]
    payload, pos, out = data[24:24 + length], 0, {}
    while pos < len(payload):
        (n,) = struct.unpack_from("<H", payload, pos)
        name = payload[pos + 2:pos + 2 + n].decode()
        pos += 2 + n
        kind, ndim = payload[pos], payload[pos + 1]
        shape = list(struct.unpack_from("<%dQ" % ndim, payload, pos + 2))
        pos += 2 + 8 * ndim
        (size,) = struct.unpack_from("<Q", payload, pos)
        out[name] = [kind, shape, bytearray(payload[pos + 8:pos + 8 + size])]
        pos += 8 + size
    return out


def write_records(records, version=1):
    payload = b""
    for name, (kind, shape, data) in records.items():
        payload += struct.pack("<H", len(name)) + name.encode() + bytes([kind, len(shape)])
        payload += struct.pack("<%dQ" % len(shape), *shape) + struct.pack("<Q", len(data)) + bytes(data)
    return MAGIC + struct.pack("<IIQ", version, 0, len(payload)) + payload + struct.pack("<Q", fnv1a64(payload))


def spoiled_model(spoil):
    """A model file maker: the fixture model's records, changed by spoil(records), re-checksummed."""
    def make(fx):
        records = read_records(fx.model_bytes)
        spoil(records)
        return write_records(records)
    return make


def set_number(records, name, index, value):
    kind, _, data = records[name]
    code, size = TYPES[kind]
    struct.pack_into("<" + code, data, index * size, value)


def _face_offsets_out_of_order(r):
    set_number(r, "template/face_offsets", 2, 1)


def _huge_record(r):
    r["pca/basis"][1] = [1000000, 1000000]


# ---- files the rows read ----
PLY_HEAD = ("ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
            "element face 2\nproperty list uchar int vertex_indices\nend_header\n")
DEEP_JSON = '{"x": ' + "[" * 100000 + "]" * 100000 + ', "points": {"pupil_right": [-3, 0, 0], "pupil_left": [3, 0, 0]}}'
TWO_POINTS = '{"points": {"pupil_right": [-3, 0, 0]}, "points": {"pupil_left": [3, 0, 0]}}'
MM_BUT_CM = '{"units": "mm", "points": {"pupil_right": [-3.1, 0, 0], "pupil_left": [3.1, 0, 0]}}'


def voicevox(**mora):
    m = {"text": "ア", "consonant": None, "consonant_length": None, "vowel": "a", "vowel_length": 0.1, "pitch": 5.0}
    m.update(mora)
    return json.dumps({"accent_phrases": [{"moras": [m], "accent": 1, "pause_mora": None}], "speedScale": 1.0,
                       "prePhonemeLength": 0.1, "postPhonemeLength": 0.1})


def manifest(subjects):
    return json.dumps({"subjects": subjects})


def point_cloud(count=2000, flat=False, nan_row=None, colour=None, kind="xyz"):
    """A scanner's XYZ (x y z r g b) or PLY file of `count` points on a face-sized cap (cm), spoiled
    as asked: all on a plane, NaN in row `nan_row`, `colour` in the first row's red."""
    import numpy as np
    z = 1 - 0.6 * (np.arange(count) + 0.5) / count
    phi = np.pi * (3 - np.sqrt(5)) * np.arange(count)
    r = np.sqrt(1 - z * z)
    points = 9 * np.stack([r * np.cos(phi), r * np.sin(phi), 0 * z if flat else z], axis=1)
    if kind == "ply":
        header = "ply\nformat ascii 1.0\nelement vertex %d\nproperty float x\nproperty float y\nproperty float z\n" \
                 "end_header\n" % count
        return header + "".join("%.4f %.4f %.4f\n" % tuple(p) for p in points)
    rows = ["%.4f %.4f %.4f 200 150 120" % tuple(p) for p in points]
    if nan_row is not None:
        rows[nan_row] = "nan nan nan 200 150 120"
    if colour is not None:
        rows[0] = rows[0].replace(" 200 ", " %s " % colour, 1)
    return "\n".join(rows) + "\n"


# A template and landmarks the point-cloud rows register onto (the fixture database's first neutral).
ONTO = "--template {db}/s000/neutral.obj --template-landmarks {db}/s000/neutral.landmarks.json " \
       "--landmarks {db}/s000/neutral.landmarks.json"


# One row: what the input is, the command (placeholders: {model} {face} {db} {tmp} and the files
# it writes by name), the message it must give (a part of the line), the exit code, the files.
class Row:
    def __init__(self, input, command, message, code=DATA, files=None):
        self.input, self.command, self.message, self.code, self.files = input, command, message, code, files or {}

    @property
    def id(self):
        return self.input


ROWS = [
    # -- the command line itself (exit 2) --
    Row("no command", "hyojo", "the following arguments are required: command", USAGE),
    Row("an unknown command", "hyojo frobnicate", "invalid choice: 'frobnicate'", USAGE),
    Row("a required option missing", "hyojo build-model --db {db}", "the following arguments are required: --out",
        USAGE),
    Row("--C -1", "hyojo build-model --db {db} --out {tmp}/m.hyojo --C -1", "argument --C: -1 must be at least 0",
        USAGE),
    Row("--gamma inf", "hyojo build-model --db {db} --out {tmp}/m.hyojo --gamma inf",
        "argument --gamma: 'inf' is not a finite number", USAGE),
    Row("--gamma nan", "hyojo build-model --db {db} --out {tmp}/m.hyojo --gamma nan",
        "argument --gamma: 'nan' is not a finite number", USAGE),
    Row("--delta -0.5", "hyojo build-model --db {db} --out {tmp}/m.hyojo --delta -0.5",
        "argument --delta: -0.5 must be at least 0", USAGE),
    Row("--variance 1.5", "hyojo build-model --db {db} --out {tmp}/m.hyojo --variance 1.5",
        "argument --variance: 1.5 must be at most 1", USAGE),
    Row("--variance 0", "hyojo build-model --db {db} --out {tmp}/m.hyojo --variance 0",
        "argument --variance: 0 must be above 0", USAGE),
    Row("--components -2", "hyojo build-model --db {db} --out {tmp}/m.hyojo --components -2",
        "argument --components: -2 must be at least 0", USAGE),
    Row("--components 2.5", "hyojo build-model --db {db} --out {tmp}/m.hyojo --components 2.5",
        "argument --components: '2.5' is not a whole number", USAGE),
    Row("--jobs 0", "hyojo build-model --db {db} --out {tmp}/m.hyojo --jobs 0", "argument --jobs: 0 must be at least 1",
        USAGE),
    Row("--out is the database folder", "hyojo build-model --db {db} --out {db}",
        "--out must be a file, not the database folder", USAGE),
    Row("--template without --template-landmarks", "hyojo build-model --db {db} --out {tmp}/m.hyojo --template {face}",
        "--template and --template-landmarks go together", USAGE),
    Row("--shape-prior-weight 0", "hyojo build-model --db {db} --out {tmp}/m.hyojo --shape-prior-weight 0",
        "argument --shape-prior-weight: 0 must be above 0", USAGE),
    Row("--shape-prior-modes for registered meshes", "hyojo build-model --db {db} --out {tmp}/m.hyojo --shape-prior-modes 5",
        "--shape-prior-modes is for registering raw scans, and", USAGE),
    Row("--frames 1e8", "hyojo generate --model {model} --face {face} --expression a --frames 1e8 --out-dir {tmp}/f",
        "argument --frames: '1e8' is not a whole number", USAGE),
    Row("--frames 100000000", "hyojo generate --model {model} --face {face} --expression a --frames 100000000 "
        "--out-dir {tmp}/f", "argument --frames: 100000000 must be at most 10000", USAGE),
    Row("--frames without --out-dir", "hyojo generate --model {model} --face {face} --expression a --frames 5",
        "--frames needs --out-dir for the per-frame meshes", USAGE),
    Row("--out-dir that is a file", "hyojo generate --model {model} --face {face} --expression a --frames 5 "
        "--out-dir {model}", "is a file; give a folder", USAGE),
    Row("generate with neither --out nor --frames", "hyojo generate --model {model} --face {face} --expression a",
        "give --out OUT.obj, or --frames F with --out-dir DIR", USAGE),
    Row("--strength nan", "hyojo generate --model {model} --face {face} --expression a --strength nan --out {tmp}/o.obj",
        "argument --strength: 'nan' is not a finite number", USAGE),
    Row("--a 0 (sigmoid)", "hyojo generate --model {model} --face {face} --expression a --a 0 --out {tmp}/o.obj",
        "argument --a: 0 must be above 0", USAGE),
    Row("--fps 0", "hyojo animate --model {model} --face {face} --text あ --fps 0 --out {tmp}/o.blend",
        "argument --fps: 0 must be at least 1", USAGE),
    Row("--fps 24.5", "hyojo animate --model {model} --face {face} --text あ --fps 24.5 --out {tmp}/o.blend",
        "argument --fps: '24.5' is not a whole number", USAGE),
    Row("--resolution abc", "hyojo animate --model {model} --face {face} --text あ --resolution abc --out {tmp}/o.blend",
        "argument --resolution: 'abc' must be WIDTHxHEIGHT", USAGE),
    Row("--resolution 0x0", "hyojo animate --model {model} --face {face} --text あ --resolution 0x0 --out {tmp}/o.blend",
        "argument --resolution: '0x0' must be WIDTHxHEIGHT", USAGE),
    Row("--smile 2", "hyojo animate --model {model} --face {face} --text あ --smile 2 --out {tmp}/o.blend",
        "argument --smile: 2 must be at most 1", USAGE),
    Row("--rate 0", "hyojo animate --model {model} --face {face} --text あ --rate 0 --out {tmp}/o.blend",
        "argument --rate: 0 must be above 0", USAGE),
    Row("--samples 0", "hyojo animate --model {model} --face {face} --text あ --samples 0 --out {tmp}/o.blend",
        "argument --samples: 0 must be at least 1", USAGE),
    Row("--start-frame -5", "hyojo animate --model {model} --face {face} --text あ --start-frame -5 --out {tmp}/o.blend",
        "argument --start-frame: -5 must be at least 0", USAGE),
    Row("two timing sources", "hyojo animate --model {model} --face {face} --text あ --lab {tmp}/x.lab --out {tmp}/o.blend",
        "give exactly one of --text, --script, --voicevox, --lab", USAGE),
    Row("animate without an output", "hyojo animate --model {model} --face {face} --text あ",
        "give --out scene.blend, --render clip.mp4, --contact-sheet sheet.png or --export face.glb", USAGE),
    Row("--render not .mp4", "hyojo animate --model {model} --face {face} --text あ --render {tmp}/clip.avi",
        "--render writes MP4 files; name it .mp4", USAGE),
    Row("--each-line without --script", "hyojo animate --model {model} --face {face} --text あ --each-line "
        "--out-dir {tmp}/c", "--each-line needs --script and --out-dir", USAGE),
    Row("--each-line --out-dir that is a file", "hyojo animate --model {model} --face {face} --script {script.txt} "
        "--each-line --out-dir {model}", "is a file; give a folder", USAGE, {"script.txt": "あ\n"}),
    Row("--strengths not numbers", "hyojo evaluate --db {db} --out-dir {tmp}/e --strengths a,b",
        "--strengths must be finite numbers separated by commas", USAGE),
    Row("--strengths inf", "hyojo evaluate --db {db} --out-dir {tmp}/e --strengths 0,inf",
        "--strengths must be finite numbers separated by commas", USAGE),
    Row("--methods unknown", "hyojo evaluate --db {db} --out-dir {tmp}/e --methods rbf,magic",
        "--methods: unknown method 'magic'", USAGE),
    Row("evaluate --out-dir that is a file", "hyojo evaluate --db {db} --out-dir {model}", "is a file; give a folder",
        USAGE),
    Row("sample-db --subjects 0", "hyojo sample-db --out {tmp}/db --subjects 0", "argument --subjects: 0 must be at least 1",
        USAGE),
    # -- model files (exit 1) --
    Row("a model file that is missing", "hyojo info --model {tmp}/none.hyojo", "none.hyojo: model file not found"),
    Row("a text file as the model", "hyojo info --model {text.hyojo}", "not a Hyojo model file",
        files={"text.hyojo": "# just text\n"}),
    Row("a truncated model", "hyojo info --model {cut.hyojo}", "truncated model file",
        files={"cut.hyojo": lambda fx: fx.model_bytes[:-100]}),
    Row("a model with a flipped byte", "hyojo info --model {flip.hyojo}", "damaged model file (checksum mismatch)",
        files={"flip.hyojo": lambda fx: fx.model_bytes[:500] + bytes([fx.model_bytes[500] ^ 0x40]) +
               fx.model_bytes[501:]}),
    Row("a model of a newer format", "hyojo info --model {new.hyojo}", "is newer than this Hyojo reads",
        files={"new.hyojo": lambda fx: fx.model_bytes[:8] + b"\x63" + fx.model_bytes[9:]}),
    Row("NaN in the PCA basis (valid checksum)", "hyojo info --model {nan.hyojo}",
        "model field 'pca/basis' holds NaN or infinite numbers",
        files={"nan.hyojo": spoiled_model(lambda r: set_number(r, "pca/basis", 3, float("nan")))}),
    Row("a PCA mean with 0 rows", "hyojo info --model {mean.hyojo}", "model field 'pca/mean' has shape [0 x 0]",
        files={"mean.hyojo": spoiled_model(lambda r: r.update({"pca/mean": [1, [0, 0], bytearray()]}))}),
    Row("a classifier label out of range", "hyojo info --model {label.hyojo}",
        "model field 'classifier/svm/labels' has the label 1000, which is out of range",
        files={"label.hyojo": spoiled_model(lambda r: set_number(r, "classifier/svm/labels", 0, 1000))}),
    Row("a class count of 1e12", "hyojo info --model {classes.hyojo}", "model field 'classifier/params' says",
        files={"classes.hyojo": spoiled_model(lambda r: set_number(r, "classifier/params", 3, 1e12))}),
    Row("rho too short", "hyojo info --model {rho.hyojo}", "model field 'classifier/svm/': rho has",
        files={"rho.hyojo": spoiled_model(lambda r: r.update({"classifier/svm/rho": [
            2, [r["classifier/svm/rho"][1][0] - 1], r["classifier/svm/rho"][2][:-8]]}))}),
    Row("a record claiming 10^12 elements", "hyojo info --model {huge.hyojo}",
        "record 'pca/basis' claims more elements than the file holds",
        files={"huge.hyojo": spoiled_model(_huge_record)}),
    Row("face offsets out of order", "hyojo info --model {faces.hyojo}",
        "model field 'template/face_offsets' is out of order",
        files={"faces.hyojo": spoiled_model(_face_offsets_out_of_order)}),
    Row("a face index past the vertices", "hyojo info --model {index.hyojo}",
        "model field 'template/face_indices' refers to vertex",
        files={"index.hyojo": spoiled_model(lambda r: set_number(r, "template/face_indices", 0, 1 << 30))}),
    # -- meshes (exit 1) --
    Row("a face mesh that is missing", "hyojo generate --model {model} --face {tmp}/none.obj --expression a "
        "--out {tmp}/o.obj", "none.obj: file not found"),
    Row("a face with another vertex count", "hyojo generate --model {model} --face {tri.obj} --expression a "
        "--out {tmp}/o.obj", "3 vertices, the model's template has", files={"tri.obj": "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"}),
    Row("an .stl face", "hyojo generate --model {model} --face {face.stl} --expression a --out {tmp}/o.obj",
        "unsupported file type '.stl'", files={"face.stl": "solid x\n"}),
    Row("an empty OBJ", "hyojo generate --model {model} --face {empty.obj} --expression a --out {tmp}/o.obj",
        "empty.obj: file is empty", files={"empty.obj": ""}),
    Row("an OBJ vertex of nan", "hyojo generate --model {model} --face {nan.obj} --expression a --out {tmp}/o.obj",
        "could be read: a coordinate is NaN, infinite or not a number",
        files={"nan.obj": "v 0 0 0\nv nan 1 0\nv 0 1 0\nf 1 2 3\n"}),
    Row("a PLY property before any element", "hyojo generate --model {model} --face {prop.ply} --expression a "
        "--out {tmp}/o.obj", "damaged PLY header (line 3: 'property' before any 'element')",
        files={"prop.ply": "ply\nformat ascii 1.0\nproperty float x\nelement vertex 1\nend_header\n0\n"}),
    Row("a damaged PLY element line", "hyojo generate --model {model} --face {element.ply} --expression a "
        "--out {tmp}/o.obj", "'element vertex 3x' needs a name and a count",
        files={"element.ply": PLY_HEAD.replace("vertex 3", "vertex 3x") + "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n3 0 2 1\n"}),
    Row("an ASCII PLY cut in its face list", "hyojo generate --model {model} --face {cut.ply} --expression a "
        "--out {tmp}/o.obj", "truncated PLY file (the header declares 3 vertices and 2 faces, 5 lines, but 4 follow it)",
        files={"cut.ply": PLY_HEAD + "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"}),
    Row("a binary PLY claiming 10^6 vertices", "hyojo generate --model {model} --face {claim.ply} --expression a "
        "--out {tmp}/o.obj", "truncated PLY file (the header declares 1000000 vertices",
        files={"claim.ply": b"ply\nformat binary_little_endian 1.0\nelement vertex 1000000\nproperty float x\n"
               b"property float y\nproperty float z\nend_header\n" + b"\0" * 24}),
    Row("an ASCII PLY vertex row split over two lines", "hyojo generate --model {model} --face {split.ply} "
        "--expression a --out {tmp}/o.obj",
        "damaged PLY body (line 11, element 'vertex' row 2: the line ends before property 'z')",
        files={"split.ply": PLY_HEAD + "0 0 0\n1 0\n0\n0 1 0\n3 0 1 2\n3 0 2 1\n"}),
    Row("a binary PLY face claiming 2^31 corners", "hyojo generate --model {model} --face {corners.ply} "
        "--expression a --out {tmp}/o.obj",
        "list 'vertex_indices' claims 2147483647 values, more than the rest of the file holds",
        files={"corners.ply": b"ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\n"
               b"property float y\nproperty float z\nelement face 1\nproperty list int int vertex_indices\n"
               b"end_header\n" + b"\0" * 36 + b"\xff\xff\xff\x7f" + b"\0" * 12}),
    Row("an unknown expression", "hyojo generate --model {model} --face {face} --expression grin --out {tmp}/o.obj",
        "unknown expression 'grin'"),
    # -- databases (exit 1) --
    Row("a manifest whose files is a list", "hyojo build-model --db {dbfiles} --out {tmp}/m.hyojo",
        "field 'files' must be an object of expression: path",
        files={"dbfiles/manifest.json": manifest([{"id": "s0", "files": ["neutral.obj"]}])}),
    Row("a manifest without subjects", "hyojo build-model --db {dbnone} --out {tmp}/m.hyojo",
        "not a readable database manifest", files={"dbnone/manifest.json": json.dumps({"kind": "mesh"})}),
    Row("a manifest whose subjects is an object", "hyojo build-model --db {dbobj} --out {tmp}/m.hyojo",
        "manifest field 'subjects' must be a list", files={"dbobj/manifest.json": json.dumps({"subjects": {"a": 1}})}),
    Row("a manifest that is not JSON", "hyojo build-model --db {dbjson} --out {tmp}/m.hyojo",
        "not a readable database manifest", files={"dbjson/manifest.json": "{subjects: ["}),
    Row("a database folder without meshes", "hyojo build-model --db {dbempty} --out {tmp}/m.hyojo", "no meshes found",
        files={"dbempty/readme.txt": "nothing here\n"}),
    # -- landmark files (exit 1) --
    Row("100,000 nested [ in a landmark JSON", "hyojo register --template {face} --template-landmarks {deep.json} "
        "--scan {face} --out {tmp}/r.obj", "values nested deeper than 64 levels", files={"deep.json": DEEP_JSON}),
    Row('two "points" keys in a landmark JSON', "hyojo register --template {face} --template-landmarks {twice.json} "
        "--scan {face} --out {tmp}/r.obj", 'the key "points" appears twice', files={"twice.json": TWO_POINTS}),
    Row("landmarks declared mm but written in cm", "hyojo register --template {face} --template-landmarks {mm.json} "
        "--scan {face} --out {tmp}/r.obj", "declares units 'mm' but its pupils are", files={"mm.json": MM_BUT_CM}),
    Row("a .pp whose <point> is not closed", "hyojo register --template {face} --template-landmarks {open.pp} "
        "--scan {face} --out {tmp}/r.obj", "a <point> tag is not closed",
        files={"open.pp": '<PickedPoints><point name="a" x="1" y="2" z="3"'}),
    Row("a landmark CSV with nan", "hyojo register --template {face} --template-landmarks {nan.csv} "
        "--scan {face} --out {tmp}/r.obj", "landmark 'pupil_right' is not finite",
        files={"nan.csv": "pupil_right,nan,0,0\npupil_left,3,0,0\n"}),
    # -- timing files (exit 1) --
    Row(".lab times NaN", "hyojo morae --lab {nan.lab}", "times nan..0.2 must be finite", files={"nan.lab": "nan 0.2 a\n"}),
    Row(".lab times 1e25", "hyojo morae --lab {big.lab}", "must be finite, 0 or more and at most 86400 s",
        files={"big.lab": "0 1e25 a\n"}),
    Row(".lab negative time", "hyojo morae --lab {neg.lab}", "must be finite, 0 or more",
        files={"neg.lab": "-0.5 0.2 a\n"}),
    Row(".lab times backwards", "hyojo morae --lab {back.lab}", "go backwards or overlap the line before",
        files={"back.lab": "0 0.3 k\n0.2 0.1 a\n"}),
    Row("VOICEVOX vowel_length 1e308", "hyojo morae --voicevox {long.json}", "vowel_length must be a number from 0 to 86400",
        files={"long.json": voicevox(vowel_length=1e308)}),
    Row("VOICEVOX vowel_length negative", "hyojo morae --voicevox {neg.json}", "vowel_length must be a number from 0",
        files={"neg.json": voicevox(vowel_length=-1)}),
    Row("VOICEVOX speedScale 0", "hyojo morae --voicevox {speed.json}", "speedScale must be a number from 0.001",
        files={"speed.json": voicevox().replace('"speedScale": 1.0', '"speedScale": 0')}),
    Row("VOICEVOX nested 100,000 deep", "hyojo morae --voicevox {deep.json}", "JSON nested too deeply",
        files={"deep.json": "[" * 100000 + "]" * 100000}),
    Row("VOICEVOX query that is not JSON", "hyojo morae --voicevox {bad.json}", "not JSON",
        files={"bad.json": "{accent_phrases"}),
    Row("morae --fps 0", "hyojo morae あ --fps 0", "argument --fps: 0 must be above 0", USAGE),
    # -- scripts and subtitles, through the API (exit: HyojoError) --
    Row("an SRT with a negative time", "hyojo.core.speech.script.read_script({neg.srt})", "has a negative time",
        files={"neg.srt": "1\n-00:00:01,000 --> 00:00:02,000\nあ\n"}),
    Row("an SRT with 75 minutes", "hyojo.core.speech.script.read_script({min.srt})", "has minutes or seconds past 59",
        files={"min.srt": "1\n00:75:00,000 --> 00:76:00,000\nあ\n"}),
    Row("an SRT ending before it starts", "hyojo.core.speech.script.read_script({back.srt})", "ends before it starts",
        files={"back.srt": "1\n00:00:02,000 --> 00:00:01,000\nあ\n"}),
    Row("an SRT block without times", "hyojo.core.speech.script.read_script({none.srt})",
        "has no 'HH:MM:SS,mmm --> HH:MM:SS,mmm' line", files={"none.srt": "1\nあ\n"}),
    Row("a script expression length 1.2.3", "hyojo.core.speech.script.read_script({hold.txt})",
        "expression length '1.2.3' is not a number of seconds", files={"hold.txt": "[expression smile_open 1.2.3]\n"}),
    Row("a script start time of 10^9 s", "hyojo.core.speech.script.read_script({start.txt})",
        "start time 1000000000 s is out of range", files={"start.txt": "1000000000 あ\n"}),
    Row("a script [smile 2]", "hyojo.core.speech.script.read_script({smile.txt})", "[smile 2] must be between 0 and 1",
        files={"smile.txt": "あ [smile 2]\n"}),
    Row("a script that is not UTF-8", "hyojo.core.speech.script.read_script({latin.txt})", "not a UTF-8 text file",
        files={"latin.txt": b"\xe9t\xe9\n"}),
    Row("a rate so slow the clip passes Blender's last frame", "hyojo.core.speech.timing.plan_timing(あ, rate=1e-6)",
        "end within Blender's frame 1048574"),
    # -- point clouds as scans (exit 1) --
    Row("a point cloud of 500 points", "hyojo register " + ONTO + " --scan {few.xyz} --out {tmp}/r.obj",
        "the scan is a point cloud of 500 points; registration needs at least 1000",
        files={"few.xyz": point_cloud(500)}),
    Row("a PLY point cloud of 10 points", "hyojo register " + ONTO + " --scan {few.ply} --out {tmp}/r.obj",
        "the scan is a point cloud of 10 points", files={"few.ply": point_cloud(10, kind="ply")}),
    Row("a point cloud all on a plane", "hyojo register " + ONTO + " --scan {flat.xyz} --out {tmp}/r.obj",
        "all points lie on a plane", files={"flat.xyz": point_cloud(flat=True)}),
    Row("a point cloud with a NaN row", "hyojo register " + ONTO + " --scan {nan.xyz} --out {tmp}/r.obj",
        "nan.xyz: line 7: a coordinate is NaN or infinite; fix or remove the row",
        files={"nan.xyz": point_cloud(nan_row=6)}),
    Row("a point cloud colour of 300", "hyojo register " + ONTO + " --scan {red.xyz} --out {tmp}/r.obj",
        "red.xyz: line 1: colour 300 is out of range (use 0-255 or 0-1)", files={"red.xyz": point_cloud(colour=300)}),
]


class Fixtures:
    """The good files every row starts from: a sample database, a model built from it, a face."""

    def __init__(self, root):
        from hyojo import cli
        self.db = str(root / "db")
        self.model = str(root / "model.hyojo")
        quiet = io.StringIO()
        with contextlib.redirect_stderr(quiet), contextlib.redirect_stdout(quiet):
            assert cli.main(["sample-db", "--out", self.db, "--subjects", "3", "--new-faces", "1"]) == 0, quiet.getvalue()
            assert cli.main(["build-model", "--db", self.db, "--out", self.model, "--method", "linear",
                             "--quiet"]) == 0, quiet.getvalue()
        self.face = os.path.join(self.db, "new_faces", "s003.obj")
        with open(self.model, "rb") as f:
            self.model_bytes = f.read()


@pytest.fixture(scope="module")
def fx(tmp_path_factory):
    return Fixtures(tmp_path_factory.mktemp("bad_input_fixtures"))


def _argv(row, fx, tmp):
    """The row's command with its placeholders filled and its files written into tmp."""
    names = {"model": fx.model, "face": fx.face, "db": fx.db, "tmp": str(tmp)}
    for name, content in row.files.items():
        path = tmp / name
        path.parent.mkdir(parents=True, exist_ok=True)
        data = content(fx) if callable(content) else content
        path.write_bytes(data if isinstance(data, bytes) else data.encode("utf-8"))
        names[name] = str(path)
        names[name.split("/")[0]] = str(tmp / name.split("/")[0])
    return [re.sub(r"\{([^}]+)\}", lambda m: names[m.group(1)], part) for part in row.command.split()]


def _run_api(argv):
    """hyojo.core.X.function(ARG) rows: the function called with the file or text given."""
    import importlib
    from hyojo.core.errors import HyojoError
    call = " ".join(argv)
    target, arg = call[:call.index("(")], call[call.index("(") + 1:call.rindex(")")]
    module, function = target.rsplit(".", 1)
    fn = getattr(importlib.import_module(module), function)
    try:
        if function == "plan_timing":
            from hyojo.core.speech.morae import texts_to_morae
            text, rate = arg.split(", rate=")
            fn(texts_to_morae([text])[0][0], rate=float(rate))
        else:
            fn(arg)
    except HyojoError as error:
        return DATA, "%s: error: %s\n" % (function, error)
    return 0, ""


def _run_cli(argv):
    from hyojo import cli
    err, out = io.StringIO(), io.StringIO()
    with contextlib.redirect_stderr(err), contextlib.redirect_stdout(out):
        try:
            code = cli.main(argv)
        except SystemExit as stop:
            code = stop.code
    return code, err.getvalue()


@pytest.mark.parametrize("row", ROWS, ids=[r.id for r in ROWS])
def test_bad_input_gives_its_message(row, fx, tmp_path):
    argv = _argv(row, fx, tmp_path)
    before = sorted(p.name for p in tmp_path.rglob("*"))
    code, stderr = _run_api(argv) if argv[0].startswith("hyojo.") else _run_cli(argv[1:])
    assert code == row.code, stderr
    assert row.message in stderr, stderr
    assert stderr.count("\n") == 1 and "Traceback" not in stderr, stderr
    if argv[0] == "hyojo":
        assert stderr.startswith("hyojo") and ": error: " in stderr, stderr
    assert sorted(p.name for p in tmp_path.rglob("*")) == before  # nothing written, not even a temp file


def test_model_files_are_unchanged_by_a_failed_command(fx, tmp_path):
    """A refused model is left as it was (the reader never writes)."""
    row = next(r for r in ROWS if r.input == "NaN in the PCA basis (valid checksum)")
    argv = _argv(row, fx, tmp_path)
    path = argv[-1]
    with open(path, "rb") as f:
        before = f.read()
    assert _run_cli(argv[1:])[0] == DATA
    with open(path, "rb") as f:
        assert f.read() == before


def test_info_into_a_closed_pipe_is_no_traceback(fx):
    """`hyojo info | head -1`: the reader closes the pipe early; no BrokenPipeError traceback."""
    r = subprocess.run("%s info --model %s | head -c 1 > /dev/null" % (HYOJO, fx.model), shell=True,
                       capture_output=True, text=True, executable="/bin/bash")
    assert "Traceback" not in r.stderr and "BrokenPipe" not in r.stderr, r.stderr


def table_rows():
    """The catalogue's rows as docs/bad-input.md shows them."""
    def cell(text):
        return text.replace("|", "\\|")
    return ["| %d | %s | `%s` | %s | %d |" % (k + 1, cell(r.input), cell(r.command), cell(r.message), r.code)
            for k, r in enumerate(ROWS)]


def test_the_docs_table_is_this_catalogue():
    with open(DOC, encoding="utf-8") as f:
        text = f.read()
    missing = [row for row in table_rows() if row not in text]
    assert not missing, "docs/bad-input.md is out of date; rows missing:\n" + "\n".join(missing[:5])
    assert len(ROWS) >= 60


if __name__ == "__main__":
    print("\n".join(table_rows()))
    sys.exit(0)
