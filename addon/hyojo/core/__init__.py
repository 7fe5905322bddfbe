"""bpy-free Hyojo core: databases, models, generation and classification.

Import the pieces you need::

    from hyojo.core import database, model
    db = database.load_database("DB")
    m = model.build_model(db, method="rbf")
"""
from .errors import HyojoError  # noqa: F401
