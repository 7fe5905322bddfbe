"""The evaluation at small size: report keys and ranges, it tells real transfer vectors from zeroed ones, and
its new observers behave on the built-in sample database (no ../shared needed)."""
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
    for observer in ("lip_reading", "dtw"):
        for condition in ("default", "fast", "smile"):
            cell = words[observer][condition]
            assert len(cell["confusion_percent"]) == 10 and 0.0 <= cell["accuracy"] <= 1.0
    # The lip reader reads what the ICT faces say; 0.8 leaves room for a word or two missed.
    assert words["lip_reading"]["default"]["accuracy"] >= 0.8


def test_sample_database_noise_curve_starts_at_the_ceiling_and_lip_reading_beats_dtw(sample_db):
    report = evaluate(sample_db, methods=("linear",), strengths=(1.0,), max_subjects=2)
    ceiling = report["ceiling_real_expressions"]["accuracy"]
    noise = report["articulation_noise"]
    assert noise["strengths"][0] == 0.0
    for variant in ("linear", NO_TRANSFER):
        curve = noise["variants"][variant]["1.0"]["accuracy"]
        # at q = 0 and the real noise level the shapes ARE the held-out subjects' real scans
        assert abs(curve[0] - ceiling) < 1e-9
    assert len(set(noise["variants"][NO_TRANSFER]["1.0"]["accuracy"])) == 1  # no transfer: q changes nothing
    assert noise["variants"]["linear"]["2.0"]["accuracy"][0] <= ceiling  # looser articulation, fewer recognised
    words = report["words"]["linear"]
    assert words["lip_reading"]["default"]["accuracy"] > words["dtw"]["default"]["accuracy"]


def test_cli_writes_report_plots_and_summary(sample_db_dir, tmp_path, capsys):
    out = tmp_path / "eval"
    alignment = tmp_path / "alignment.json"
    alignment.write_text(json.dumps({"median_ms": 12.0, "p95_ms": 40.0}))
    assert cli.main(["evaluate", "--db", sample_db_dir, "--out-dir", str(out), "--methods", "rbf",
                     "--strengths", "0,1", "--max-subjects", "1", "--reading-limit", "5",
                     "--alignment", str(alignment)]) == 0
    assert {"report.json", "summary.md", "confusion_expressions.png", "strength_curves.png", "confusion_words.png",
            "articulation_noise.png"} <= set(os.listdir(out))
    report = json.loads((out / "report.json").read_text())
    assert report["methods"] == ["rbf"] and report["strengths"] == [0.0, 1.0]
    assert report["speech"]["alignment"]["p95_ms"] == 40.0
    summary = (out / "summary.md").read_text()
    assert "lip reading" in summary and "own articulation" in summary and "p95_ms" in summary
    assert cli.main(["evaluate", "--db", sample_db_dir, "--out-dir", str(out), "--methods", "svm"]) == 2
    assert "unknown method 'svm'" in capsys.readouterr().err
