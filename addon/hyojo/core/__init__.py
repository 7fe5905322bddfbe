"""bpy-free Hyojo core, one subpackage per pipeline stage:

    scan/    raw scans -> template correspondence (scan registration)
    model/   databases -> PCA + transfer-vector model; the evaluation
    fit/     the template put onto an artist's own mesh (face fit)
    speech/  Japanese text -> timed morae -> mouth weights per frame
    sample/  the built-in procedural sample database

and a few shared modules (errors, atomic writes, progress, mesh IO, easing, expression and
shape-key names). Import the pieces you need::

    from hyojo.core.model import database, model
    db = database.load_database("DB")
    m = model.build_model(db, method="rbf")
"""
from .errors import HyojoError  # noqa: F401
