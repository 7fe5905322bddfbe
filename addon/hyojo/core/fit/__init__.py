"""Face fit: putting the template onto an artist's own mesh, so a model made in the template
topology drives any face (face_fit)."""
