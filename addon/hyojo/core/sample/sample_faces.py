"""The built-in sample database: procedural people (head, nose, eyes, brows, lips that part, a jaw
that opens), each with the paper's eight expressions, in one shared topology. It needs no external
data, so the whole pipeline (model, new face, animation, render) runs anywhere, e.g. in `make demo`.

Frame and units as the ICT corpus: centimetres, x = the subject's left, y = up, z = forward.
The surface is a grid over a head-shaped ellipsoid (front and sides), with a slit along the mouth
line (upper and lower lips are separate rows, so the mouth can open) and a dark mouth interior.
"""
import json
import os

import numpy as np

from ..atomic import write_text_atomically
from ..expressions import ALL_EXPRESSIONS
from ..meshio import write_mesh

COLUMNS, ROWS = 96, 112          # grid: around the head x chin-to-crown
THETA_MAX = 0.78 * np.pi         # the grid wraps this far around each side (ears at ~0.55 pi)
PHI_MIN, PHI_MAX = -0.52 * np.pi, 0.47 * np.pi
HEAD = (7.5, 11.5, 9.5)          # half width, half height, depth of the average head (cm)
MOUTH_Y = -5.8                   # the mouth line (cm); eyes at +1.0, chin near -10
MOUTH_PHI = float(np.arcsin(MOUTH_Y / HEAD[1]))
MOUTH_HALF_WIDTH = float(np.arcsin(2.4 / (HEAD[0] * np.cos(MOUTH_PHI))))  # corners at x = +-2.4 cm
EYE = (3.1, 1.0)
UNITS = "cm"

# Expression recipes: jaw opening (degrees), mouth stretch (x scale), pucker (forward cm),
# corners up (cm), cheek raise (cm). Per-subject gains scale them.
RECIPES = {
    "neutral": dict(jaw=0.0, stretch=0.0, forward=0.0, corners=0.0, cheeks=0.0),
    "a": dict(jaw=17.0, stretch=0.04, forward=0.0, corners=0.0, cheeks=0.0),
    "i": dict(jaw=4.0, stretch=0.16, forward=-0.1, corners=0.15, cheeks=0.1),
    "u": dict(jaw=3.0, stretch=-0.28, forward=0.9, corners=0.0, cheeks=0.0),
    "e": dict(jaw=9.0, stretch=0.10, forward=0.0, corners=0.05, cheeks=0.05),
    "o": dict(jaw=12.0, stretch=-0.16, forward=0.5, corners=0.0, cheeks=0.0),
    "smile_closed": dict(jaw=0.0, stretch=0.14, forward=-0.2, corners=0.75, cheeks=0.45),
    "smile_open": dict(jaw=11.0, stretch=0.16, forward=-0.2, corners=0.8, cheeks=0.5),
}


def _grid_topology():
    """Vertex table (theta, phi, is_lower_lip_copy) and quads. The mouth slit duplicates the row at
    the mouth line between the corners: quads below it use the copies."""
    theta = np.linspace(-THETA_MAX, THETA_MAX, COLUMNS)
    phi = np.linspace(PHI_MIN, PHI_MAX, ROWS)
    mouth_row = int(np.argmin(np.abs(phi - MOUTH_PHI)))
    slit = np.nonzero(np.abs(theta) < MOUTH_HALF_WIDTH)[0][1:-1]  # corners stay joined
    grid = np.arange(ROWS * COLUMNS).reshape(ROWS, COLUMNS)
    copies = {c: ROWS * COLUMNS + k for k, c in enumerate(slit)}
    quads = []
    for r in range(ROWS - 1):
        for c in range(COLUMNS - 1):
            q = [grid[r, c], grid[r, c + 1], grid[r + 1, c + 1], grid[r + 1, c]]
            if r + 1 == mouth_row:  # the row under the mouth line joins the lower-lip copies
                q[2] = copies.get(c + 1, q[2])
                q[3] = copies.get(c, q[3])
            quads.append(q)
    th, ph = np.meshgrid(theta, phi)
    uv = np.concatenate([np.stack([th.ravel(), ph.ravel()], 1), np.stack([theta[slit], np.full(len(slit), phi[mouth_row])], 1)])
    lower_copy = np.zeros(len(uv), bool)
    lower_copy[ROWS * COLUMNS:] = True
    return uv, lower_copy, np.array(quads, np.int32), grid, mouth_row


def _interior(n_around=24, n_deep=6):
    """A dark pouch behind the lips (its own patch of the mesh): (u, w) params and quads."""
    u = np.linspace(0, 2 * np.pi, n_around, endpoint=False)
    w = np.linspace(0.15, 1.0, n_deep)
    uu, ww = np.meshgrid(u, w)
    quads = []
    for r in range(n_deep - 1):
        for c in range(n_around):
            a, b = r * n_around + c, r * n_around + (c + 1) % n_around
            quads.append([a, a + n_around, b + n_around, b])
    return np.stack([uu.ravel(), ww.ravel()], 1), np.array(quads, np.int32)


class SampleFaces:
    """Subject k of a seed is always the same person, whatever the number of subjects."""

    def __init__(self, seed=0):
        self.seed = seed
        self.uv, self.lower_copy, quads, self.grid, self.mouth_row = _grid_topology()
        self.interior_uv, interior_quads = _interior()
        self.faces = np.concatenate([quads, interior_quads + len(self.uv)])
        self.vertex_count = len(self.uv) + len(self.interior_uv)

    def identity(self, k):
        r = np.random.default_rng([self.seed, k, 1])
        g = lambda sd: float(np.exp(r.normal(0, sd)))  # noqa: E731
        return dict(width=HEAD[0] * g(0.05), height=HEAD[1] * g(0.04), depth=HEAD[2] * g(0.04),
                    nose=g(0.12), nose_width=g(0.1), eye_spacing=EYE[0] * g(0.05), lips=g(0.15),
                    jaw_width=g(0.05), brow=g(0.2), chin=g(0.2), cheeks=g(0.2),
                    tint=np.clip(np.array([0.86, 0.66, 0.55]) * np.exp(r.normal(0, 0.07, 3)), 0, 1),
                    gain=np.exp(r.normal(0, 0.12, len(RECIPES["neutral"]))))

    def _base(self, p):
        th, ph = self.uv[:, 0], self.uv[:, 1]
        x = p["width"] * np.sin(th) * np.cos(ph)
        y = p["height"] * np.sin(ph)
        z = p["depth"] * np.cos(th) * np.cos(ph)
        jaw = np.clip(-y / p["height"], 0, 1)  # narrower towards the chin
        x = x * (1 - 0.18 * jaw ** 1.5 * (2 - p["jaw_width"]))
        return np.stack([x, y, z], 1)

    def _surface(self, p):
        base = self._base(p)
        normal = base / np.linalg.norm(base, axis=1, keepdims=True)
        x, y = base[:, 0], base[:, 1]
        front = np.clip(base[:, 2] / p["depth"] * 3, 0, 1)  # features live on the front only

        def bump(x0, y0, sx, sy, h):
            return h * np.exp(-((x - x0) / sx) ** 2 - ((y - y0) / sy) ** 2)

        e, n = p["eye_spacing"], p["nose"]
        bridge = np.clip((1.2 - y) / 4.0, 0, 1) * (y > -3.0)
        height = (bump(0, -2.8, 0.95 * p["nose_width"], 1.0, 2.3 * n)                       # nose tip
                  + bridge * 1.3 * n * np.exp(-(x / (0.55 * p["nose_width"])) ** 2)          # bridge
                  + bump(1.05 * p["nose_width"], -3.2, 0.55, 0.5, 0.9 * n)                   # nostril wings
                  + bump(-1.05 * p["nose_width"], -3.2, 0.55, 0.5, 0.9 * n)
                  - bump(e, EYE[1], 1.5, 1.0, 0.9) - bump(-e, EYE[1], 1.5, 1.0, 0.9)         # sockets
                  + bump(e, EYE[1], 0.9, 0.55, 0.55) + bump(-e, EYE[1], 0.9, 0.55, 0.55)     # eyeballs
                  + bump(0, 2.7, 3.8, 0.7, 0.55 * p["brow"])                                 # brow ridge
                  + bump(3.4, -2.6, 1.8, 1.6, 0.5 * p["cheeks"]) + bump(-3.4, -2.6, 1.8, 1.6, 0.5 * p["cheeks"])
                  + bump(0, -9.6, 2.0, 1.2, 0.7 * p["chin"])                                 # chin
                  + bump(0, MOUTH_Y + 0.5, 1.9, 0.45, 0.6 * p["lips"])                        # upper lip
                  + bump(0, MOUTH_Y - 0.65, 1.7, 0.55, 0.75 * p["lips"])                      # lower lip
                  - bump(0, MOUTH_Y - 1.9, 1.6, 0.5, 0.35))                                  # under the lip
        height = height * front
        th = self.uv[:, 0]
        ears = 1.4 * np.exp(-((np.abs(th) - 0.5 * np.pi) / 0.12) ** 2 - ((y - 0.2) / 2.6) ** 2)
        return base + (height + ears)[:, None] * normal

    def _mouth_interior(self, p, surface):
        mid = surface[self.grid[self.mouth_row, COLUMNS // 2]]
        u, w = self.interior_uv[:, 0], self.interior_uv[:, 1]
        return np.stack([1.8 * w * np.cos(u), 0.8 * w * np.sin(u) + mid[1] - 0.1, mid[2] - 1.3 - 2.0 * (1 - w)], 1)

    def expression(self, k, name, p=None):
        """(vertices (V, 3), colours (V, 3)) of subject k in one expression."""
        p = p or self.identity(k)
        recipe = {key: value * g for (key, value), g in zip(RECIPES[name].items(), p["gain"])}
        surface = self._surface(p)
        interior = self._mouth_interior(p, surface)
        v = np.concatenate([surface, interior])
        th = np.concatenate([self.uv[:, 0], np.zeros(len(interior))])
        ph = np.concatenate([self.uv[:, 1], np.full(len(interior), MOUTH_PHI)])
        mouth_y = surface[self.grid[self.mouth_row, COLUMNS // 2], 1]
        mouth_z = surface[self.grid[self.mouth_row, COLUMNS // 2], 2]
        # Mouth region weight (lips, around them), for stretch, pucker and smile.
        m = np.exp(-(v[:, 0] / (p["width"] * 0.42)) ** 2 - ((v[:, 1] - mouth_y) / 2.2) ** 2) * (np.cos(th) > 0.2)
        x = v[:, 0] * (1 + recipe["stretch"] * m)
        z = v[:, 2] + recipe["forward"] * m * np.exp(-((v[:, 1] - mouth_y) / 1.2) ** 2)
        y = v[:, 1] + recipe["corners"] * m * (v[:, 0] / 2.2) ** 2 * np.exp(-((v[:, 1] - mouth_y) / 1.5) ** 2)
        y = y + recipe["cheeks"] * np.exp(-((np.abs(v[:, 0]) - 3.0) / 1.3) ** 2 - ((v[:, 1] - (mouth_y + 3.2)) / 1.4) ** 2)
        v = np.stack([x, y, z], 1)
        # Jaw: everything under the mouth line (and the lower-lip copies, and the pouch's lower half)
        # turns about an axis behind the mouth; the weight fades towards the ears.
        below = np.concatenate([(self.uv[:, 1] < MOUTH_PHI - 1e-9) | self.lower_copy, interior[:, 1] < mouth_y - 0.2])
        lateral = np.clip((6.5 - np.abs(v[:, 0])) / 2.5, 0, 1) * (v[:, 2] > -2.0)
        weight = np.where(below, 1.0, 0.0) * lateral
        angle = np.radians(recipe["jaw"]) * weight
        pivot_y, pivot_z = mouth_y + 2.5, mouth_z - 8.0
        dy, dz = v[:, 1] - pivot_y, v[:, 2] - pivot_z
        v[:, 1] = pivot_y + dy * np.cos(angle) - dz * np.sin(angle)
        v[:, 2] = pivot_z + dy * np.sin(angle) + dz * np.cos(angle)
        return v.astype(np.float32), self._colors(p, th, ph, len(interior))

    def _colors(self, p, th, ph, n_interior):
        base = self._base(p)
        x = np.concatenate([base[:, 0], np.zeros(n_interior)])
        y = np.concatenate([base[:, 1], np.full(n_interior, MOUTH_Y)])
        c = np.tile(p["tint"], (len(x), 1))
        lips = np.exp(-(x / 2.3) ** 8 - ((y - MOUTH_Y) / 0.85) ** 4)[:, None]
        c = c * (1 - 0.6 * lips) + 0.6 * lips * np.array([0.70, 0.25, 0.28])
        e = p["eye_spacing"]
        for s in (-1, 1):
            brow = np.exp(-((x - s * (e + 0.2)) / 1.5) ** 4 - ((y - (EYE[1] + 1.75 + 0.12 * (x * s - e))) / 0.32) ** 2)
            c = c * (1 - 0.8 * brow[:, None]) + 0.8 * brow[:, None] * np.array([0.16, 0.11, 0.08])
            d = np.sqrt(((x - s * e) / 1.05) ** 2 + ((y - EYE[1]) / 0.5) ** 2)
            c[d < 1.0] = [0.92, 0.91, 0.88]
            r = np.hypot(x - s * e, y - EYE[1])
            c[(r < 0.5) & (d < 1.0)] = [0.30, 0.20, 0.12]
            c[(r < 0.22) & (d < 1.0)] = [0.03, 0.03, 0.03]
        c[len(x) - n_interior:] = [0.07, 0.02, 0.02]
        return np.clip(c, 0, 1).astype(np.float32)

    def landmarks(self, vertices, p):
        """Landmarks on the surface: the paper's frame points and a few for registration."""
        base = self._base(p)
        surface = vertices[: len(self.uv)]
        front = base[:, 2] > 0

        def at(x0, y0, lower=False):
            d = (base[:, 0] - x0) ** 2 + (base[:, 1] - y0) ** 2 + np.where((self.lower_copy != lower) | ~front, 1e6, 0)
            return surface[int(np.argmin(d))].tolist()

        e, (ey) = p["eye_spacing"], EYE[1]
        return {"pupil_right": at(-e, ey), "pupil_left": at(e, ey), "glabella": at(0, ey + 1.6),
                "subnasale": at(0, -3.9), "lm30": at(0, -2.8), "lm08": at(0, -10.0),
                "lm36": at(-e - 1.0, ey), "lm39": at(-e + 1.0, ey), "lm42": at(e - 1.0, ey), "lm45": at(e + 1.0, ey),
                "lm48": at(-2.4, MOUTH_Y), "lm54": at(2.4, MOUTH_Y), "lm51": at(0, MOUTH_Y + 0.6),
                "lm57": at(0, MOUTH_Y - 0.7, lower=True)}


def write_sample_database(out, subjects=8, seed=0, progress=None, extra_faces=0):
    """Write `subjects` people x 8 expressions as DIR/sNNN/EXPR.obj (+ .landmarks.json) with a
    manifest.json in make_face_db.py's layout, and template.obj (subject-average neutral).
    `extra_faces` more neutral faces (not in the database) go to DIR/new_faces/ for trying models."""
    if subjects < 2:
        from ..errors import HyojoError
        raise HyojoError("a sample database needs at least 2 subjects, got %d" % subjects)
    faces = SampleFaces(seed)
    os.makedirs(out, exist_ok=True)
    offsets = np.arange(0, 4 * len(faces.faces) + 1, 4, dtype=np.int32)
    indices = faces.faces.ravel().astype(np.int32)
    entries, neutrals = [], []
    total = subjects * len(ALL_EXPRESSIONS) + extra_faces
    done = 0
    for k in range(subjects + extra_faces):
        p = faces.identity(k)
        sid = "s%03d" % k
        folder = os.path.join(out, sid if k < subjects else "new_faces")
        os.makedirs(folder, exist_ok=True)
        names = ALL_EXPRESSIONS if k < subjects else ("neutral",)
        files, lms = {}, {}
        for e in names:
            v, c = faces.expression(k, e, p)
            stem = e if k < subjects else sid
            write_mesh(os.path.join(folder, stem + ".obj"), v, offsets, indices, c)
            lm_path = os.path.join(folder, stem + ".landmarks.json")
            write_text_atomically(lm_path, json.dumps({"units": UNITS, "points": faces.landmarks(v, p)}, indent=1))
            files[e] = os.path.relpath(os.path.join(folder, stem + ".obj"), out)
            lms[e] = os.path.relpath(lm_path, out)
            if e == "neutral" and k < subjects:
                neutrals.append(v)
            done += 1
            if progress:
                progress(done / total, "%s %s" % (sid, e))
        if k < subjects:
            entries.append({"id": sid, "files": files, "landmarks": lms})
    mean = np.mean(neutrals, axis=0)
    write_mesh(os.path.join(out, "template.obj"), mean, offsets, indices)
    mean_p = faces.identity(0)
    write_text_atomically(os.path.join(out, "template.landmarks.json"),
                          json.dumps({"units": UNITS, "points": faces.landmarks(mean, mean_p)}, indent=1))
    manifest = {"format_version": 1, "kind": "mesh", "units": UNITS, "expressions": list(ALL_EXPRESSIONS),
                "template": {"mesh": "template.obj", "landmarks": "template.landmarks.json"},
                "coordinate_frame": "x = subject's left, y = up, z = forward",
                "subjects": entries, "generator": {"name": "hyojo sample-db", "seed": seed}}
    write_text_atomically(os.path.join(out, "manifest.json"), json.dumps(manifest, indent=1))
    return out
