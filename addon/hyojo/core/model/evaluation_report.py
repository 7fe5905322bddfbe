"""Writes an evaluation report: report.json, PNG plots (matplotlib, Agg) and summary.md."""
import json
import os

import numpy as np

from ..atomic import write_text_atomically
from .evaluation import NO_TRANSFER

SHORT = ["a", "i", "u", "e", "o", "smile_c", "smile_o"]
# The paper's words in romaji: the plots' fonts need not have kana
WORD_LABELS = ["daigaku", "amerika", "itaria", "kinekuto", "umigame", "burajiru", "eizou", "ejiputo", "sobieto", "housei"]


def _heatmap(ax, matrix, labels, title):
    m = np.asarray(matrix, float)
    ax.imshow(m, vmin=0, vmax=100, cmap="Blues")
    ax.set_xticks(range(len(labels)))
    ax.set_yticks(range(len(labels)))
    ax.set_xticklabels(labels, rotation=60, fontsize=7)
    ax.set_yticklabels(labels, fontsize=7)
    ax.set_xlabel("chosen", fontsize=8)
    ax.set_ylabel("shown", fontsize=8)
    ax.set_title(title, fontsize=9)
    for i in range(m.shape[0]):
        for j in range(m.shape[1]):
            if m[i, j] >= 0.5:
                ax.text(j, i, "%.0f" % m[i, j], ha="center", va="center", fontsize=6,
                        color="white" if m[i, j] > 60 else "black")


OBSERVER_TITLES = {"lip_reading": "lip reading", "dtw": "DTW"}


def _word_confusions(plt, report, path):
    """Both word observers (rows) at every condition (columns), for the first method."""
    words, method = report["words"], report["methods"][0]
    observers, conditions = words["observers"], list(words["conditions"])
    fig, axes = plt.subplots(len(observers), len(conditions), figsize=(3.6 * len(conditions), 3.6 * len(observers)),
                             squeeze=False)
    labels = WORD_LABELS if len(words["words"]) == len(WORD_LABELS) else ["w%d" % (k + 1) for k in range(len(words["words"]))]
    for r, observer in enumerate(observers):
        for c, condition in enumerate(conditions):
            cell = words[method][observer][condition]
            setting = words["conditions"][condition]
            _heatmap(axes[r][c], cell["confusion_percent"], labels, "%s, %s: %.0f%%\n(%g morae/s, smile %g, %s)" % (
                OBSERVER_TITLES.get(observer, observer), condition, 100 * cell["accuracy"],
                setting["morae_per_second"], setting["smile"], method))
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def _noise_curves(plt, report, path):
    """Accuracy against q with the held-out subjects' own articulation added, per method and noise
    scale; the per-expression curves of the first method at the middle scale beside it."""
    noise = report["articulation_noise"]
    q, scales = noise["strengths"], noise["scales"]
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(10, 4.6))
    styles = ["-", "--", ":"]
    for k, scale in enumerate(scales):
        for n, variant in enumerate(report["methods"] + [NO_TRANSFER]):
            curve = noise["variants"][variant][str(scale)]["accuracy"]
            ax1.plot(q, [100 * a for a in curve], styles[k % len(styles)], color="C%d" % n, marker="o", markersize=3,
                     label=("no transfer" if variant == NO_TRANSFER else variant) + ", noise x%g" % scale)
    ax1.set_xlabel("strength q")
    ax1.set_ylabel("recognised, % (own articulation added)")
    ax1.grid(alpha=0.3)
    ax1.legend(fontsize=6, ncol=len(scales), loc="upper center", bbox_to_anchor=(0.5, -0.16))
    scale = str(scales[len(scales) // 2])
    per = np.asarray(noise["variants"][report["methods"][0]][scale]["per_expression_percent"])
    for c, name in enumerate(SHORT):
        ax2.plot(q, per[:, c], marker="o", markersize=3, label=name)
    ax2.set_xlabel("strength q")
    ax2.set_ylabel("recognised, %% per expression (%s, noise x%s)" % (report["methods"][0], scale))
    ax2.grid(alpha=0.3)
    ax2.legend(fontsize=7, ncol=4, loc="upper center", bbox_to_anchor=(0.5, -0.16))
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def _noise_lines(report):
    noise = report["articulation_noise"]
    lines = ["", "Observer with the held-out subjects' own articulation added (x scale), accuracy at q = "
             + ", ".join("%g" % q for q in noise["strengths"]) + ":", "",
             "| variant | noise | accuracy % by q | peak |", "|---|---|---|---|"]
    for variant, by_scale in noise["variants"].items():
        for scale, cell in by_scale.items():
            lines.append("| %s | x%s | %s | %.1f%% at q = %g |" % (
                "no transfer" if variant == NO_TRANSFER else variant, "%g" % float(scale),
                " / ".join("%.1f" % (100 * a) for a in cell["accuracy"]), 100 * cell["peak"]["accuracy"],
                cell["peak"]["q"]))
    return lines


def _word_lines(report):
    words = report["words"]
    conditions = list(words["conditions"])
    lines = ["", "Words recognised (%), generated shapes at q = 1 against the subject's real-shape references:", "",
             "| method | observer | " + " | ".join(conditions) + " |", "|---|---|" + "---|" * len(conditions)]
    for m in report["methods"]:
        for observer in words["observers"]:
            lines.append("| %s | %s | %s |" % (m, OBSERVER_TITLES.get(observer, observer), " | ".join(
                "%.1f" % (100 * words[m][observer][c]["accuracy"]) for c in conditions)))
    lines.append("")
    lines.append("Paper Table 3 (people): %.0f%% on average." % np.mean(report["paper"]["table3_words_diagonal_percent"]))
    return lines


def _speech_lines(speech):
    reading, alignment = speech["reading"], speech["alignment"]
    lines = [""]
    if reading.get("available"):
        lines.append("Reading as said (%s, %d sentences, %s): %.2f%% of morae wrong, %.1f%% of sentences exact, lip "
                     "closures %.1f%% recall / %.1f%% precision." % (
                         reading["corpus"], reading["sentences"], reading["dictionary"],
                         100 * reading["mora_error_rate"], 100 * reading["sentence_accuracy"],
                         100 * reading["closure_recall"], 100 * reading["closure_precision"]))
    else:
        lines.append("Reading accuracy: not measured (%s)." % reading["reason"])
    if alignment.get("available"):
        lines.append("Alignment to synthetic recordings (%s): %s" % (alignment["source"], json.dumps(
            {k: v for k, v in alignment.items() if k not in ("available", "source")}, ensure_ascii=False)))
    else:
        lines.append("Alignment error on synthetic recordings: not measured (%s)." % alignment["reason"])
    return lines


def write_report(report, out_dir):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    os.makedirs(out_dir, exist_ok=True)
    write_text_atomically(os.path.join(out_dir, "report.json"), json.dumps(report, indent=1, ensure_ascii=False))
    methods, strengths = report["methods"], report["strengths"]
    q_show = str(1.0 if 1.0 in strengths else strengths[-1])

    panels = [(report["paper"]["table1_motion_capture_percent"], "paper Table 1 (motion capture, people)"),
              (report["paper"]["table2_impression_transfer_percent"], "paper Table 2 (transfer, people)"),
              (report["ceiling_real_expressions"]["confusion_percent"], "real scans (observer ceiling)")]
    panels += [(report["observer"][m][q_show]["confusion_percent"], "%s, q=%s (observer)" % (m, q_show)) for m in methods]
    fig, axes = plt.subplots(1, len(panels), figsize=(3.0 * len(panels), 3.3))
    for ax, (matrix, title) in zip(np.atleast_1d(axes), panels):
        _heatmap(ax, matrix, SHORT, title)
    fig.tight_layout()
    fig.savefig(os.path.join(out_dir, "confusion_expressions.png"), dpi=110)
    plt.close(fig)

    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(9, 3.4))
    for v in methods + [NO_TRANSFER]:
        q = strengths
        ax1.plot(q, [report["observer"][v][str(x)]["mean_margin"] for x in q], marker="o",
                 label="no transfer (q ignored)" if v == NO_TRANSFER else v)
        ax2.plot(q, [report["generation_error"][v][str(x)]["mean_mm"] for x in q], marker="o", label=v)
    ax1.set_xlabel("strength q")
    ax1.set_ylabel("observer margin (higher = clearer)")
    ax2.set_xlabel("strength q")
    ax2.set_ylabel("generation error, mean mm (face region)")
    ax1.legend(fontsize=7)
    ax1.grid(alpha=0.3)
    ax2.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(out_dir, "strength_curves.png"), dpi=110)
    plt.close(fig)

    if "words" in report:
        _word_confusions(plt, report, os.path.join(out_dir, "confusion_words.png"))
    _noise_curves(plt, report, os.path.join(out_dir, "articulation_noise.png"))

    lines = ["# Evaluation summary", "",
             "Database: %(root)s, %(subjects)d subjects (%(held_out)d held out in turn), face region "
             "%(region_vertices)d vertices." % report["database"], "",
             "| variant | " + " | ".join("q=%g accuracy / margin / error mm" % q for q in strengths) + " |",
             "|---|" + "---|" * len(strengths)]
    for v in methods + [NO_TRANSFER]:
        cells = ["%.0f%% / %.3f / %.2f" % (100 * report["observer"][v][str(q)]["accuracy"],
                                           report["observer"][v][str(q)]["mean_margin"],
                                           report["generation_error"][v][str(q)]["mean_mm"]) for q in strengths]
        lines.append("| %s | %s |" % (v if v != NO_TRANSFER else "no transfer", " | ".join(cells)))
    lines += ["", "Observer on the held-out subjects' real scans (ceiling): %.1f%%."
              % (100 * report["ceiling_real_expressions"]["accuracy"])]
    lines += _noise_lines(report)
    if "words" in report:
        lines += _word_lines(report)
    if "speech" in report:
        lines += _speech_lines(report["speech"])
    write_text_atomically(os.path.join(out_dir, "summary.md"), "\n".join(lines) + "\n")
    return os.path.join(out_dir, "summary.md")
