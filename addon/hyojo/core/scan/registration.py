"""Raw scans to the template topology (the paper's normalisation and resampling), file level.

`register_files` fits the template to one scan; `register_database` does every scan of a scan
database (each subject's neutral, then its other scans tracked from it; progress per scan) and returns a Database in template topology, in the
paper's normalised frame (pupils on x, glabella at the origin, glabella-subnasale on -y), ready
for build_model. The geometry work is native (native/core/src/hyojo/scan/).
"""
import os
from dataclasses import dataclass
from typing import Optional

import numpy as np

from ... import native
from ..model.database import database_from_vertices, landmarks_file_for, scan_database_folder
from ..errors import HyojoError, native_call
from ..expressions import ALL_EXPRESSIONS
from ..meshio import Mesh, read_mesh
from .parallel import available_cores, run_reporting
from .shape_prior import Blendshapes, ShapePrior, read_blendshapes, read_shape_prior
from .units import MM_PER_UNIT


def read_landmarks(path):
    """JSON ({"units", "points"}), MeshLab .pp or CSV name,x,y,z -> (names, points (L, 3), units)."""
    data = native_call(native.load().read_landmarks, os.fspath(path))
    return list(data["names"]), np.asarray(data["points"], np.float32), data["units"]


# register_files keywords that are arrays: register_scan takes them beside its options.
ARRAY_OPTIONS = ("initial_vertices", "shape_prior_mean", "shape_prior_modes", "expression_modes")
# Flat keywords for fields of the nested option groups.
_GROUPED_OPTIONS = {"shape_prior_weight": ("shape_prior_options", "prior_weight"),
                    "shape_prior_landmark_weight": ("shape_prior_options", "landmark_weight"),
                    "expression_prior_weight": ("expression_prior_options", "prior_weight")}


def registration_options(**settings):
    """The native RegistrationOptions from flat keywords: its own fields (threads, surface_warp, ...),
    those of its ICP (stiffness, nested_dissection, ...) and the prior weights above."""
    options = native.load().RegistrationOptions()
    for key, value in settings.items():
        if key in _GROUPED_OPTIONS:
            group, field = _GROUPED_OPTIONS[key]
            setattr(getattr(options, group), field, value)
        elif hasattr(options, key):
            setattr(options, key, value)
        elif hasattr(options.nicp, key):
            setattr(options.nicp, key, value)
        else:
            raise HyojoError("registration: there is no option %r" % key)
    return options


def _similarity_apply(sim, points):
    r, t, s = np.asarray(sim["R"], float), np.asarray(sim["t"], float), float(sim["s"])
    return (s * np.asarray(points, float) @ r.T + t).astype(np.float32)


def register_files(template, template_landmarks, scan_path, landmarks_path=None, progress=None, shape_prior=None,
                   **options):
    """Register the template (a Mesh and (names, points, units)) to one scan file. Returns the
    native result dict: vertices (scan frame), vertices_normalized, colors, matched, report, ...
    `shape_prior` (a ShapePrior) is fitted first unless the options give a start shape."""
    scan = read_mesh(scan_path)
    landmarks_path = landmarks_path or landmarks_file_for(os.fspath(scan_path))
    if not landmarks_path:
        raise HyojoError("%s: no landmarks file (expected %s)" % (scan_path, os.path.splitext(os.fspath(scan_path))[0]
                                                                  + ".landmarks.json"))
    names, points, units = read_landmarks(landmarks_path)
    tnames, tpoints, tunits = template_landmarks
    if shape_prior is not None and "initial_vertices" not in options:
        options.update(shape_prior.native_options())
    arrays = {key: options.pop(key) for key in ARRAY_OPTIONS if key in options}
    try:
        settings = registration_options(template_units=tunits or "", scan_units=units or "", **options)
        return native_call(native.load().register_scan, template.vertices, template.face_offsets,
                           template.face_indices, tnames, tpoints, scan.vertices, scan.face_offsets,
                           scan.face_indices, scan.colors, names, points, settings, progress=progress, **arrays)
    except HyojoError as error:
        raise HyojoError("%s: %s" % (scan_path, error)) from None


def _inverse_apply(sim, points):
    r, t, s = np.asarray(sim["R"], float), np.asarray(sim["t"], float), float(sim["s"])
    return ((np.asarray(points, float) - t) @ r / s).astype(np.float32)


def _units_of(scan_path):
    """Units the scan's landmarks file declares ("" when it does not say or cannot be read)."""
    path = landmarks_file_for(os.fspath(scan_path))
    try:
        return read_landmarks(path)[2] if path else ""
    except HyojoError:
        return ""  # register_files reports it with the scan's name


def tracking_options(neutral_result, scan_path, blendshapes=None):
    """register_files options that start a scan of the same subject from its registered neutral
    (and fit the template's `blendshapes`, a Blendshapes, on it first)."""
    start = neutral_result["vertices_normalized"]
    unit_from, unit_to = neutral_result["report"]["scan_units"], _units_of(scan_path)
    if unit_from in MM_PER_UNIT and unit_to in MM_PER_UNIT:
        start = start * np.float32(MM_PER_UNIT[unit_from] / MM_PER_UNIT[unit_to])
    options = {"initial_vertices": np.ascontiguousarray(start, np.float32)}
    if blendshapes is not None:
        options.update(blendshapes.native_options())
    return options


def in_start_frame(result):
    """A tracked result's vertices in its start shape's frame (the neutral's normalised frame)."""
    return _inverse_apply(result["initial_alignment"], result["vertices_normalized"])


def register_tracked(template, template_landmarks, scan_path, landmarks_path, neutral_path, neutral_landmarks_path=None,
                     progress=None, shape_prior=None, blendshapes=None):
    """Register the subject's neutral scan, then `scan_path` starting from it (fitting the template's
    `blendshapes` first, when given). Returns (result, neutral result);
    result["vertices_in_neutral_frame"] is the scan in the neutral's normalised frame."""
    from ..progress import scaled
    neutral = register_files(template, template_landmarks, neutral_path, neutral_landmarks_path,
                             progress=scaled(progress, 0.0, 0.5), shape_prior=shape_prior)
    result = register_files(template, template_landmarks, scan_path, landmarks_path, progress=scaled(progress, 0.5, 1.0),
                            **tracking_options(neutral, scan_path, blendshapes))
    result["vertices_in_neutral_frame"] = in_start_frame(result)
    return result, neutral


def register_database(root, template_path, template_landmarks_path, progress=None, skip_failed=False, track=True,
                      shape_prior=None, shape_prior_modes=None, blendshapes=None, shape_prior_weight=None,
                      jobs=None):
    """Register every scan of a database folder onto the template. Returns (Database, reports,
    failures). Without skip_failed, any failure raises HyojoError listing every failed scan.

    Each subject's neutral is registered first; with `track` (default) the subject's other scans
    start from it: rigidly re-posed on the scan, warped only where the landmarks clearly moved,
    then fitted. Their results are put in the neutral's frame, so an expression's displacement
    carries neither the landmark frame's noise nor the neutral's sliding on the template.
    `template_path` None: the face pack's skin, with its prior (PRIOR_MODES modes) and blendshapes
    unless `shape_prior` or `blendshapes` say "none" or name a file.
    `shape_prior`: a path to a prior .npz (core.shape_prior; its first `shape_prior_modes` modes, held
    with `shape_prior_weight`) or a ShapePrior, fitted to every scan that does not start from its
    neutral. `blendshapes`: a path to the template's expression blendshapes
    (core.shape_prior.read_blendshapes) or a Blendshapes, fitted on the neutral first whenever a scan
    is tracked. `jobs` subjects are registered at a time (default: one per core), each scan on its
    share of the cores; the results do not depend on it. Progress is reported from the calling
    thread, one step per scan."""
    setup = _DatabaseRegistration.read(template_path, template_landmarks_path, track, shape_prior, shape_prior_modes,
                                       shape_prior_weight, blendshapes)
    if jobs is not None and (not isinstance(jobs, int) or jobs < 1):
        raise HyojoError("jobs must be a whole number of 1 or more (it is %r)" % (jobs,))
    subjects, files = scan_database_folder(root)
    keys = [(s, e) for s in subjects for e in ALL_EXPRESSIONS if (s, e) in files]
    jobs, setup.threads = _share_cores(jobs, len(subjects))
    tasks = [lambda report, subject=subject: setup.register_subject(subject, files, report) for subject in subjects]
    results, reports, failures, in_neutral_frame = _collect(run_reporting(tasks, jobs), keys, progress)
    if failures and not skip_failed:
        raise HyojoError("%d of %d scans failed to register: %s" % (len(failures), len(keys), "; ".join(
            "%s/%s: %s" % (s, e, msg) for (s, e), msg in sorted(failures.items()))))
    db = _registered_database(root, subjects, results, in_neutral_frame, setup.template, setup.template_landmarks)
    return db, reports, failures


@dataclass
class _DatabaseRegistration:
    """What every scan of a database is registered with, and how one subject's scans are done."""
    template: Mesh
    template_landmarks: tuple          # (names, points, units)
    track: bool
    shape_prior: Optional[ShapePrior]
    blendshapes: Optional[Blendshapes]
    threads: int = 0                   # per scan; 0: all the cores

    @classmethod
    def read(cls, template_path, template_landmarks_path, track, shape_prior, shape_prior_modes, shape_prior_weight,
             blendshapes):
        """The template, its landmarks and the priors (paths are read, in the template's units)."""
        if template_path is None:  # the face pack, with its prior and blendshapes unless told otherwise
            from ..face_pack import load_face_pack
            from .pack_template import PRIOR_MODES, chosen, pack_template
            pack = load_face_pack()
            template, template_landmarks = pack_template(pack)
            shape_prior = chosen(shape_prior, pack.path)
            if shape_prior == pack.path and shape_prior_modes is None:
                shape_prior_modes = PRIOR_MODES
            blendshapes = chosen(blendshapes, pack.path if track else None)
        else:
            from .pack_template import chosen
            template = read_mesh(template_path)
            template_landmarks = read_landmarks(template_landmarks_path)
            shape_prior, blendshapes = chosen(shape_prior, None), chosen(blendshapes, None)
        if shape_prior is not None and not isinstance(shape_prior, ShapePrior):
            shape_prior = read_shape_prior(shape_prior, template.vertex_count, template_landmarks[2],
                                           shape_prior_modes, shape_prior_weight)
        if blendshapes is not None and not track:
            raise HyojoError("blendshapes are fitted on each subject's neutral while tracking; they need track=True")
        if blendshapes is not None and not isinstance(blendshapes, Blendshapes):
            blendshapes = read_blendshapes(blendshapes, template.vertex_count, template_landmarks[2])
        return cls(template, template_landmarks, track, shape_prior, blendshapes)

    def register_subject(self, subject, files, report):
        """Registers one subject's scans, neutral first; reports (key, result, error, vertices in
        the neutral's frame) for each."""
        neutral = None
        for expression in ALL_EXPRESSIONS:  # neutral comes first
            key = (subject, expression)
            if key not in files:
                continue
            options = {"threads": self.threads}
            tracked = self.track and expression != "neutral" and neutral is not None
            if tracked:
                options.update(tracking_options(neutral, files[key], self.blendshapes))
            result, error, aligned = None, None, None
            if self.track and expression != "neutral" and neutral is None and (subject, "neutral") in files:
                error = "not registered: the neutral scan of %s failed" % subject
            else:
                try:
                    result = register_files(self.template, self.template_landmarks, files[key],
                                            shape_prior=self.shape_prior, **options)
                except HyojoError as exc:
                    error = str(exc)
            if result is not None:
                if expression == "neutral":
                    neutral = result
                aligned = in_start_frame(result) if tracked else result["vertices_normalized"]
            report((key, result, error, aligned))


def _share_cores(jobs, subjects):
    """(subjects registered at a time, threads per scan): one subject per core unless told."""
    cores = available_cores()
    jobs = max(1, min(jobs or cores, subjects))
    # The ICP's factorisation runs on one core, so several scans at a time use the cores better
    # than one scan on all of them.
    return jobs, max(1, cores // jobs) if jobs > 1 else 0


def _collect(reported, keys, progress):
    """Gathers what the subjects report, a progress step per scan, into (results, reports, failures,
    vertices in the neutral's frame), reports and failures in database order."""
    results, failures, reports, in_neutral_frame = {}, {}, {}, {}
    for done, (key, result, error, vertices) in enumerate(reported, 1):
        if error:
            failures[key] = error
        else:
            results[key] = result
            reports[key] = result["report"]
            in_neutral_frame[key] = vertices
        if progress:  # the first word stays the same, so a log gets a line per 10% and per failure
            progress(done / len(keys), "failed %s/%s" % key if error else "registered %s/%s (%.2f mm from the scan)"
                     % (key[0], key[1], result["report"]["mean_distance_mm"]))
    # In database order, whatever order the jobs finished in.
    reports = {k: reports[k] for k in keys if k in reports}
    failures = {k: failures[k] for k in keys if k in failures}
    return results, reports, failures, in_neutral_frame


def _registered_database(root, subjects, results, in_neutral_frame, template, template_landmarks):
    """The Database of the subjects whose neutral registered, in the first neutral's normalised frame."""
    kept = [s for s in subjects if (s, "neutral") in results]
    if len(kept) < 2:
        raise HyojoError("%s: fewer than 2 subjects have a registered neutral scan" % root)
    units = {results[(s, "neutral")]["report"]["scan_units"] for s in kept}
    if len(units) > 1:
        raise HyojoError("%s: the scans mix units %s; convert them to one" % (root, ", ".join(sorted(units))))
    names, points, _ = template_landmarks
    to_normalized = results[(kept[0], "neutral")]["template_to_normalized"]
    return database_from_vertices(
        os.fspath(root), kept, in_neutral_frame, Mesh(template.vertices, template.face_offsets, template.face_indices),
        landmarks=dict(zip(names, _similarity_apply(to_normalized, points).tolist())), units=units.pop())
