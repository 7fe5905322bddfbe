"""Simulated range scans with their faces dropped: what a scanner that writes raw points gives
(a PLY without faces, or XYZRGB text), with the scan's landmarks and ground truth beside it."""
import os
import shutil

import numpy as np

from hyojo.core.meshio import read_mesh, write_mesh


def as_point_cloud(scan_path, out_stem, kind="ply"):
    """The scan at `scan_path` written at `out_stem` + .ply (binary, no faces) or .xyz (x y z r g b,
    colours 0-255), its landmarks and truth copied beside it. Returns the cloud's path."""
    scan = read_mesh(scan_path)
    base = os.path.splitext(os.fspath(scan_path))[0]
    for extra in (".landmarks.json", ".truth.npz"):
        if os.path.exists(base + extra):
            shutil.copyfile(base + extra, os.fspath(out_stem) + extra)
    path = os.fspath(out_stem) + "." + kind
    if kind == "ply":
        write_mesh(path, scan.vertices, colors=scan.colors)
    else:
        rows = np.hstack([scan.vertices, np.round(scan.colors * 255)])
        np.savetxt(path, rows, fmt=["%.6f"] * 3 + ["%d"] * 3)
    return path
