"""Writes an evaluation report: report.json, PNG plots (matplotlib, Agg) and summary.md."""
import json
import os

import numpy as np

from ..atomic import write_text_atomically
from .evaluation import NO_TRANSFER

SHORT = ["a", "i", "u", "e", "o", "smile_c", "smile_o"]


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
        words = report["words"]["words"]
        fig, axes = plt.subplots(1, len(methods), figsize=(4.2 * len(methods), 4.0))
        for ax, m in zip(np.atleast_1d(axes), methods):
            _heatmap(ax, report["words"][m]["confusion_percent"], ["w%d" % (k + 1) for k in range(len(words))],
                     "words, %s (DTW observer)" % m)
        fig.tight_layout()
        fig.savefig(os.path.join(out_dir, "confusion_words.png"), dpi=110)
        plt.close(fig)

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
    if "words" in report:
        lines += ["", "Words (DTW observer, generated vs real-shape references): " +
                  ", ".join("%s %.0f%%" % (m, 100 * report["words"][m]["accuracy"]) for m in methods) +
                  " (paper Table 3, people: %.0f%% on average)." % np.mean(report["paper"]["table3_words_diagonal_percent"])]
    write_text_atomically(os.path.join(out_dir, "summary.md"), "\n".join(lines) + "\n")
    return os.path.join(out_dir, "summary.md")
