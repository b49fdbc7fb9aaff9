"""The glossy bonus part (parts/glossy.py) without binaries: the seeded inputs are what the
hints need (non-symmetric, channels distinct, well conditioned), the expected product is the
definition (checked against explicit loops), and each known mistake — computed here by its own
loops, not by the part's alternatives — gets its hint while a correct answer gets none.
With the reference binary: the part scores full marks for the reference (mutants:
test_mutants.py)."""
from __future__ import annotations

import numpy as np
import pytest

from prtgrade import hints
from prtgrade.parts import glossy

from grade_testutil import built_binary, has_command


def loops(M, light, kc, index):
    """out[g, j, c] = Σ_k M_g[index(j, k)] · light[k, c] by plain loops."""
    out = np.zeros((M.shape[0], kc, 3))
    for g in range(M.shape[0]):
        flat = M[g, :kc, :kc].astype(np.float64).ravel()
        for j in range(kc):
            for k in range(kc):
                for c in range(3):
                    out[g, j, c] += flat[index(j, k, kc)] * light[k, c]
    return out


def row_major(j, k, kc):
    return j * kc + k


@pytest.fixture(scope="module")
def data():
    M, light = glossy.random_inputs(seed=3, order=3, count=4)
    return M, light, glossy.numpy_product(M, light, 16)


def test_inputs_are_seeded_and_fit_the_hints(data):
    M, light, _ = data
    M2, light2 = glossy.random_inputs(seed=3, order=3, count=4)
    assert np.array_equal(M, M2) and np.array_equal(light, light2)
    assert M.dtype == np.float32 and M.shape == (4, 16, 16) and light.shape == (16, 3)
    sv = np.linalg.svd(M.astype(np.float64), compute_uv=False)
    # M = I + 0.5 G/√K: singular values ≈ 1 ± 0.5·2 at worst (Marchenko–Pastur edge); measured
    # for this seed at orders 2–4: σ in [0.24, 1.76], condition ≤ 7.3, ‖M − Mᵀ‖/‖M‖ ≈ 0.6.
    assert sv.min() > 0.05 and sv.max() < 2.5 and (sv.max(1) / sv.min(1)).max() < 50
    asym = np.linalg.norm(M - np.swapaxes(M, 1, 2)) / np.linalg.norm(M)
    assert asym > 0.3, asym  # Mᵀ·l is O(1) away from M·l
    assert np.all(np.abs(light) >= 0.2 / 4 - 1e-12)  # no zero row: every column of M counts
    assert np.abs(light[:, 0] - light[:, 1]).min() > 0 and np.abs(light[:, 1] - light[:, 2]).min() > 0


def test_expected_is_the_definition(data):
    M, light, exp = data
    # loops and einsum: same float64 products, different order: ≲ 16·ε·Σ|M||l| ≪ 1e-12
    assert hints.rel_err(exp, loops(M, light, 16, row_major)) < 1e-12
    lead = glossy.numpy_product(M, light, 9)  # the leading block for --order 2
    assert hints.rel_err(lead, loops(M, light, 9, row_major)) < 1e-12


MISTAKES = {
    "transposed": lambda M, light: loops(M, light, 16, lambda j, k, kc: k * kc + j),
    "row0": lambda M, light: loops(M, light, 16, lambda j, k, kc: k),
    "channel:R": lambda M, light: loops(M, np.repeat(light[:, :1], 3, axis=1), 16, row_major),
}


@pytest.mark.parametrize("key", sorted(MISTAKES))
def test_each_mistake_gets_its_hint(data, key):
    M, light, exp = data
    got = MISTAKES[key](M, light)
    hs = hints.diagnose(got, exp, alternatives=glossy._alternatives(M, light, exp), alt_tol=1e-6)
    assert [h.key for h in hs] == [key]


def test_no_hint_for_a_correct_or_unrelated_answer(data):
    M, light, exp = data
    alts = glossy._alternatives(M, light, exp)
    assert hints.diagnose(exp.copy(), exp, alternatives=alts, alt_tol=1e-6) == []
    noise = exp + np.random.default_rng(0).normal(0, 0.1, exp.shape)
    assert hints.diagnose(noise, exp, alternatives=alts, alt_tol=1e-6) == []
    # ρ/π multiplied in (the lobe has them): the generic π scale hint
    hs = hints.diagnose(exp / np.pi, exp, alternatives=alts, alt_tol=1e-6)
    assert [h.key for h in hs] == [f"scale:{1 / np.pi:.6g}"]


REF = built_binary("prtlab-ref")


@pytest.mark.slow
@pytest.mark.binaries
@pytest.mark.skipif(not has_command(REF, "glossy-apply"), reason="prtlab-ref glossy-apply not built")
def test_reference_passes_the_glossy_part(tmp_path, sandbox_dir):
    """The reference binary as the student: product and render cases, public and hidden."""
    import shutil

    from prtgrade.grader import grade_submission

    student = sandbox_dir / "prtlab"
    shutil.copy(REF, student)
    student.chmod(0o755)
    (tmp_path / "sub").mkdir()
    run = grade_submission(tmp_path / "sub", tmp_path / "out", hidden=True, parts=["glossy"],
                           student_binary=student)
    assert run.tests and all(t.passed for t in run.tests), [t.output for t in run.tests]
