"""The evaluation at small size: report keys and ranges, and it tells real transfer vectors from zeroed ones."""
import json
import os

from hyojo import cli
from hyojo.core.model.evaluation import NO_TRANSFER, evaluate


def test_report_keys_ranges_and_transfer_beats_no_transfer(mesh_db):
    report = evaluate(mesh_db, methods=("linear",), strengths=(1.0,), max_subjects=3)
    assert report["database"]["held_out"] == 3 and report["database"]["region_vertices"] > 100
    for variant in ("linear", NO_TRANSFER):
        obs = report["observer"][variant]["1.0"]
        assert 0.0 <= obs["accuracy"] <= 1.0
        assert all(abs(sum(row) - 100) < 0.5 for row in obs["confusion_percent"])
        err = report["generation_error"][variant]["1.0"]
        assert 0.0 < err["mean_mm"] < err["p95_mm"] < 50.0 and 0.0 < err["relative"] < 2.0
    assert 0.5 <= report["ceiling_real_expressions"]["accuracy"] <= 1.0
    # The transfer vectors push each expression away from the others: the observer's margin at
    # q = 1 must beat the zeroed transfer vectors (q ignored), or the evaluation cannot tell them apart.
    assert report["observer"]["linear"]["1.0"]["mean_margin"] > report["observer"][NO_TRANSFER]["1.0"]["mean_margin"]
    words = report["words"]["linear"]
    assert len(words["confusion_percent"]) == 10 and 0.0 <= words["accuracy"] <= 1.0


def test_cli_writes_report_plots_and_summary(mesh_db_dir, tmp_path, capsys):
    out = tmp_path / "eval"
    assert cli.main(["evaluate", "--db", mesh_db_dir, "--out-dir", str(out), "--methods", "rbf",
                     "--strengths", "0,1", "--max-subjects", "2", "--no-words"]) == 0
    assert {"report.json", "summary.md", "confusion_expressions.png", "strength_curves.png"} <= set(os.listdir(out))
    report = json.loads((out / "report.json").read_text())
    assert report["methods"] == ["rbf"] and report["strengths"] == [0.0, 1.0]
    assert cli.main(["evaluate", "--db", mesh_db_dir, "--out-dir", str(out), "--methods", "svm"]) == 2
    assert "unknown method 'svm'" in capsys.readouterr().err
