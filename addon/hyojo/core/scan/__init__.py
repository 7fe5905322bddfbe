"""Raw scans to correspondence: scan registration onto the template (registration), the
morphable-model shape prior and blendshapes it may use (shape_prior), one subject per core
(parallel), and the unit table (units)."""
