"""Draws docs/images/architecture.png: Hyojo's data flow, each stage shown by a crop of a picture
the real add-on rendered (docs/images/*) and labelled with the folders that do its work.

    /usr/bin/python3 docs/tools/render_architecture.py
"""
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.image as mpimg  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.patches import FancyArrowPatch  # noqa: E402

IMAGES = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "images")

# (title, what it is, Python folder, C++ folder, picture, crop rows, crop columns)
STAGES = [
    ("raw scans", "range scans with colour,\ntheir own topology", "core/scan/", "native/.../mesh/",
     "registration.png", (20, 400), (0, 300)),
    ("correspondence", "every scan on the\ntemplate's vertices", "core/scan/", "native/.../scan/",
     "registration.png", (20, 400), (300, 600)),
    ("model", "PCA + SVM transfer\nvectors (.hyojo)", "core/model/", "native/.../model/",
     "evaluation/strength_curves.png", None, None),
    ("shapes", "a new face's\nexpressions", "core/model/, core/fit/", "native/.../model/, fit/",
     "expressions.png", (0, 400), (400, 800)),
    ("shape keys", "sliders on the\nartist's mesh", "api/, blender/, editor/", "-",
     "addon_sidebar.png", (812, 1092), (1100, 1290)),
    ("clip", "words keyed on the\ntimeline, rendered", "core/speech/, blender/", "-",
     "demo_contact_sheet.png", (0, 240), (0, 640)),
]


def crop(name, rows, cols):
    image = mpimg.imread(os.path.join(IMAGES, name))
    if rows:
        image = image[rows[0]:rows[1]]
    if cols:
        image = image[:, cols[0]:cols[1]]
    return image


def main(out=os.path.join(IMAGES, "architecture.png")):
    figure = plt.figure(figsize=(16, 4.4), dpi=100)
    figure.patch.set_facecolor("white")
    width, gap = 0.135, 0.032
    axes = []
    for i, (title, what, python, native, picture, rows, cols) in enumerate(STAGES):
        left = 0.02 + i * (width + gap)
        ax = figure.add_axes([left, 0.40, width, 0.50])
        ax.imshow(crop(picture, rows, cols), aspect="auto")
        ax.set_xticks([])
        ax.set_yticks([])
        ax.set_title(title, fontsize=13, fontweight="bold")
        centre = left + width / 2
        figure.text(centre, 0.33, what, ha="center", va="top", fontsize=10)
        figure.text(centre, 0.15, "Python: " + python, ha="center", va="top", fontsize=9,
                    family="monospace", color="#1f4e8c")
        figure.text(centre, 0.08, "C++: " + native, ha="center", va="top", fontsize=9,
                    family="monospace", color="#8c3b1f")
        axes.append((left, width))
    for (left, w), (next_left, _) in zip(axes, axes[1:]):
        figure.patches.append(FancyArrowPatch((left + w + 0.004, 0.65), (next_left - 0.004, 0.65),
                                              transform=figure.transFigure, arrowstyle="-|>",
                                              mutation_scale=18, color="#444444"))
    figure.text(0.5, 0.005, "Faces from the ICT-FaceKit model (MIT, USC Institute for Creative Technologies) "
                "and Hyojo's sample faces, rendered by the add-on.", ha="center", va="bottom",
                fontsize=8, color="#555555")
    figure.savefig(out)
    print("wrote", out)


if __name__ == "__main__":
    main()
