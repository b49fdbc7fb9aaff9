"""The grader against known answers: the reference scores 100 % on two seeds, the untouched
stubs score 0 without a grader error, and every mutant (autograder/mutants/mutants.toml)
loses points exactly in the parts it breaks, with the expected hint.

Builds are shared: the framework is compiled once into the grader's slot template and each
mutant rebuilds only the lesson file it changes (grade_submission(incremental=True))."""
from __future__ import annotations

from pathlib import Path

import pytest

from prtgrade import mutants
from prtgrade.grader import grade_submission

from grade_testutil import REPO, built_binary, has_command

REF = built_binary("prtlab-ref")
pytestmark = [pytest.mark.slow, pytest.mark.binaries,
              pytest.mark.skipif(not (has_command(REF, "precompute") and has_command(REF, "render")
                                      and has_command(REF, "project")),
                                 reason="prtlab-ref with project/precompute/render not built yet")]

MUTANTS = mutants.load_mutants(REPO)
TRANSFER_PARTS = ("unshadowed", "shadowed", "interreflected")


# The grader builds its own prtlab-ref from this tree (<state>/ref, cached): a reference
# binary from another checkout may have a different framework (visibility offsets, …) than
# the stub template, which shows up as spurious failures of the reference.


def by_part(run) -> dict[str, tuple[float, float, list[str]]]:
    out: dict[str, list] = {}
    for t in run.tests:
        s = out.setdefault(t.part, [0.0, 0.0, []])
        s[0] += t.score
        s[1] += t.max_score
        if not t.passed:
            s[2].append(t.output)
    return {k: (v[0], v[1], v[2]) for k, v in out.items()}


def no_grader_errors(run):
    errs = [t.output for t in run.tests if "grader error" in t.output]
    assert not errs, errs[0]


@pytest.fixture(scope="module")
def reference_submission(tmp_path_factory) -> Path:
    return mutants.as_submission(REPO, tmp_path_factory.mktemp("reference-sub"))


@pytest.mark.parametrize("seed", [1, 2])
def test_reference_scores_full_marks(reference_submission, tmp_path, seed):
    run = grade_submission(reference_submission, tmp_path, hidden=True, seed=seed, jobs=2,
                           incremental=True)
    no_grader_errors(run)
    failed = [f"{t.name}: {t.output}" for t in run.tests if not t.passed]
    assert not failed, "\n\n".join(failed)
    assert abs(run.score - run.max_score) < 1e-6 and run.max_score > 100


def test_stubs_score_zero(tmp_path):
    empty = tmp_path / "empty"
    empty.mkdir()
    run = grade_submission(empty, tmp_path / "out", jobs=2)
    no_grader_errors(run)
    assert run.score == 0, [t.name for t in run.tests if t.passed]
    assert (tmp_path / "out" / "results.json").is_file()
    light = [t for t in run.tests if t.part == "light"]
    assert all("not implemented" in t.output for t in light), light[0].output


@pytest.mark.parametrize("seed", [1, 3])
def test_stubs_score_zero_on_hidden_transfer_cases(tmp_path, seed):
    """Seeds 1 and 3 drew a lone sphere for a hidden shadowed or interreflected case: convex,
    so no ray is blocked and nothing bounces, and the stub's interreflection (its bounce-0
    input passed through) was exact there: 3.33 of 10 points for an untouched stub."""
    empty = tmp_path / "empty"
    empty.mkdir()
    run = grade_submission(empty, tmp_path / "out", jobs=2, hidden=True, seed=seed,
                           parts=["shadowed", "interreflected"])
    no_grader_errors(run)
    assert any("hidden" in t.tags for t in run.tests)
    assert run.score == 0, [t.name for t in run.tests if t.passed]


@pytest.mark.parametrize("mutant", MUTANTS, ids=[m.name for m in MUTANTS])
def test_mutant_is_caught(mutant, tmp_path):
    sub = mutants.as_submission(REPO, tmp_path / "sub", mutant)
    run = grade_submission(sub, tmp_path / "out", jobs=2, incremental=True, hidden=mutant.hidden)
    no_grader_errors(run)
    parts = by_part(run)
    if mutant.flip_margin:  # a public and a hidden case fail by ≥ the margin, not by a hair
        for hidden in (False, True):
            clear = [t.name for t in run.tests if t.part in mutant.fails and not t.passed and
                     ("hidden" in t.tags) == hidden and
                     t.details["metrics"]["FLIP mean"] >=
                     mutant.flip_margin * t.details["metrics"]["FLIP mean max"]]
            assert clear, (f"{mutant.name}: no {'hidden' if hidden else 'public'} case fails "
                           f"with FLIP mean ≥ {mutant.flip_margin}× its limit")
    for part, (score, max_score, outputs) in parts.items():
        if part in mutant.fails:
            assert score < max_score - 1e-9, f"{mutant.name} not caught by {part}"
            shown = "\n---\n".join(outputs)
            for word in mutant.hints:
                named = [word in o for o in outputs]
                assert any(named), f"{mutant.name}: no hint containing {word!r} in:\n{shown}"
                if mutant.hint_in_every_case:
                    assert all(named), \
                        f"{mutant.name}: a failed case of {part} without {word!r}:\n{shown}"
            if part in TRANSFER_PARTS:  # report.html's pictures of the failed transfer
                pictures = [t.details.get("images", []) for t in run.tests
                            if t.part == part and not t.passed]
                assert any(len(p) == 3 for p in pictures), \
                    f"{mutant.name}: no failed {part} case has its three shaded pictures"
        else:
            assert score == pytest.approx(max_score), \
                f"{mutant.name} also lost points in {part}:\n" + "\n---\n".join(outputs)
