import json

from prtgrade import report
from prtgrade.results import (RunResult, TestResult, check_gradescope_schema, write_failed_everything,
                              write_results)


def test_results_json_schema(tmp_path):
    run = RunResult(tests=[TestResult("a", 5, 5, "ok"), TestResult("b", 5, 1.5, "half",
                                                                   visibility="after_due_date")])
    doc = json.loads(write_results(run, tmp_path).read_text())
    assert check_gradescope_schema(doc) == []
    assert doc["score"] == 6.5 and doc["max_score"] == 10
    assert [t["status"] for t in doc["tests"]] == ["passed", "failed"]
    assert doc["tests"][1]["number"] == "2"


def test_scores_are_clamped_and_finite(tmp_path):
    run = RunResult(tests=[TestResult("nan", 5, float("nan")), TestResult("big", 5, 50)])
    doc = json.loads(write_results(run, tmp_path).read_text())
    assert [t["score"] for t in doc["tests"]] == [0.0, 5.0]
    assert check_gradescope_schema(doc) == []


def test_failed_everything_keeps_planned_tests(tmp_path):
    planned = [TestResult("x", 3), TestResult("y", 7)]
    doc = json.loads(write_failed_everything(tmp_path, "boom", planned).read_text())
    assert doc["score"] == 0 and doc["max_score"] == 10
    assert all("boom" in t["output"] for t in doc["tests"])
    assert check_gradescope_schema(doc) == []


def test_schema_checker_catches_errors():
    assert check_gradescope_schema({"score": 1, "tests": [{"name": "a"}], "output": ""})


def test_report_is_self_contained(tmp_path):
    from prtgrade import images
    import numpy as np

    uri = images.png_data_uri(np.random.default_rng(0).random((8, 8, 3)))
    t = TestResult("img <b>", 1, 0, "differs & more",
                   details={"metrics": {"FLIP": 0.5}, "worst": [{"where": "k 1", "got": 1.0}],
                            "images": [("ref", uri)]})
    html = report.write_report(RunResult(tests=[t]), tmp_path).read_text()
    assert "data:image/png;base64," in html
    assert "img &lt;b&gt;" in html and "differs &amp; more" in html
    assert "http://" not in html and "https://" not in html
