"""Models inside Blender: load (cached by path and modification time) and build from a database
folder, registering raw scans onto their template first when the database needs it."""
import os

from ..blender.paths import bpy_path
from ..core.errors import HyojoError
from ..core.model.model import Model, build_model_from_folder

# Loaded models are a cache of files, keyed by absolute path; the .blend stores only the path.
_models = {}
# Registering the scans is most of a raw-scan build; the model fit gets the last tenth of the bar.
REGISTRATION_SHARE = 0.9


def load_model(path):
    """Load a .hyojo model (cached by path and modification time)."""
    path = os.path.abspath(bpy_path(path))
    try:   # one stat: a slider move asks this every time
        stamp = os.path.getmtime(path)
    except OSError:
        stamp = None
    cached = _models.get(path)
    if cached is None or cached[0] != stamp:
        _models[path] = (stamp, Model.load(path))
    return _models[path][1]


def build_model(db_dir, progress=None, template=None, template_landmarks=None, skip_failed=False,
                on_scan=None, shape_prior=None, shape_prior_modes=None, blendshapes=None, shape_prior_weight=None,
                jobs=None, **options):
    """Build a model from a database folder (see hyojo.core.model.model.build_model for the options).
    A database of raw scans (manifest kind "scan", or when `template` is given) is registered onto
    the template first (default: the face pack's, with its prior and blendshapes), with
    `shape_prior` (an .npz of identity modes, its first `shape_prior_modes`, held to their spread
    with `shape_prior_weight`; "none": no prior) and the template's expression `blendshapes` (an
    .npz, fitted before each tracked scan; "none": none), `jobs` subjects at a time (default one
    per core); `on_scan(subject, expression, error_or_None)` hears about every scan."""
    from ..core.model.model import build_model as build_from_database
    from ..core.progress import scaled
    from ..core.model.database import is_scan_database
    root = bpy_path(db_dir)
    if not (template or is_scan_database(root)):
        if shape_prior or blendshapes:
            raise HyojoError("%s: a %s is for registering raw scans; this database needs no registration"
                             % (root, "shape prior" if shape_prior else "blendshape file"))
        model, _db = build_model_from_folder(root, progress=progress, **options)
        return model
    from ..core.scan.pack_template import registration_template
    template, template_landmarks = registration_template(root, bpy_path(template) if template else None,
                                                         bpy_path(template_landmarks) if template_landmarks else None)
    from ..core.scan.registration import register_database
    db, reports, failures = register_database(root, template, template_landmarks,
                                              progress=scaled(progress, 0.0, REGISTRATION_SHARE),
                                              skip_failed=skip_failed,
                                              shape_prior=_file_or_none(shape_prior),
                                              shape_prior_modes=shape_prior_modes,
                                              shape_prior_weight=shape_prior_weight,
                                              blendshapes=_file_or_none(blendshapes),
                                              jobs=jobs)
    if on_scan:
        for key in reports:
            on_scan(key[0], key[1], None)
        for key, error in failures.items():
            on_scan(key[0], key[1], error)
    return build_from_database(db, progress=scaled(progress, REGISTRATION_SHARE, 1.0), **options)


def _file_or_none(setting):
    """A prior or blendshape setting: a file (Blender-relative paths resolved), "none", or None (the default)."""
    if not setting:
        return None
    return setting if setting.strip().lower() == "none" else bpy_path(setting)
