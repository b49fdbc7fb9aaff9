"""Part 1 mistakes as a student of a release makes them, each named in Part 1's own terms.

Found by the student5 walk-through of a release: Part 1 has no BRDF and no samples, but a light
off by 1/π or π was explained with the transfer's ρ/π and Monte Carlo weights."""
import math

import numpy as np

from prtgrade.parts import light

RNG = np.random.default_rng(5)
EXP = RNG.normal(size=(9, 3))


def _hint(got):
    hs = light.light_hints(got, EXP, {})
    assert len(hs) == 1, hs
    return hs[0].text


def test_a_light_divided_by_pi_is_not_blamed_on_the_transfer():
    text = _hint(EXP / math.pi)
    assert "1/π" in text and "Part 1" in text and "applied twice" not in text


def test_a_light_times_pi_names_no_brdf_of_the_light():
    text = _hint(EXP * math.pi)
    assert "π× too large" in text and "Lambertian BRDF ρ/π is missing" not in text


def test_scales_that_speak_of_samples_speak_of_texels_in_part1():
    for s in (4 * math.pi, 0.5, 2.0):
        text = _hint(EXP * s)
        assert "4π/N" not in text and "hemisphere weight" not in text, (s, text)


def test_the_condon_shortley_phase_removed_is_named():
    """A student who evaluates Y_k without the (−1)^m phase (or "fixes" eval_sh's) negates every
    odd-m coefficient; before, the only hint was the generic 'direction permuted or mirrored'."""
    K = EXP.shape[0]
    m = np.array([k - int(math.isqrt(k)) * (int(math.isqrt(k)) + 1) for k in range(K)])
    got = EXP * np.where(m % 2 == 0, 1.0, -1.0)[:, None]
    text = _hint(got)
    assert "Condon" in text and "(−1)^m" in text


def test_an_exception_of_the_students_code_is_named_as_theirs():
    """A project_light that reads y.at(coeffs): the grader said 'exit status 3: an internal error
    in prtlab (a failed assertion or out of memory)' and the output 'internal error:
    vector::_M_range_check…' (the student5 walk-through). The framework now names the part
    (transfer/lesson_guard.h) and the grader says the exit 3 is the student's code's."""
    from prtgrade.parts import common
    from prtgrade.sandbox import StepResult

    err = ("prtlab project: error in the lesson's code: project_light (the student lesson's code) "
           "threw std::out_of_range: vector::_M_range_check: __n (which is 9) >= this->size() "
           "(which is 9)")
    msg = common.step_message("project", StepResult(["prtlab"], 3, "", err, 0.1))
    assert "Hint: your project_light threw" in msg and "not a bug of the framework" in msg, msg
    assert "your project_light threw std::out_of_range (" in msg, msg
    bare = "prtlab project: error in the lesson's code: project_light (the student lesson's code) " \
           "threw an exception that is not a std::exception"
    msg = common.step_message("project", StepResult(["prtlab"], 3, "", bare, 0.1))
    assert "threw an exception that is not a std::exception (" in msg, msg


def test_a_light_accumulated_in_float_is_not_called_a_constant_factor():
    """A float accumulator: 1.5e-6 off, and nearly a pure scale (0.999999). make grade said
    'exactly 0.999999 × the expected one everywhere: a constant factor is wrong' (the student5
    walk-through), pointing at the weights instead of at the float."""
    got = (EXP * (1 - 1.2e-6)).astype(np.float32).astype(np.float64)
    hs = light.light_hints(got, EXP, {})
    assert [h.key for h in hs] == ["float32"], hs
    assert "double" in hs[0].text


def test_a_loop_that_stops_before_the_last_band_is_named():
    """for (k = 0; k < order * order; ++k): the last band is all zero, the rest right. make grade
    gave only the worst entry (the student5 walk-through)."""
    exp = RNG.normal(size=(16, 3))  # order 3
    got = exp.copy()
    got[9:] = 0.0
    hs = light.light_hints(got, exp, {})
    assert [h.key for h in hs] == ["bands-missing"], hs
    assert "k < 9" in hs[0].text and "(order+1)² = 16" in hs[0].text
    right_but_band1_wrong = exp.copy()
    right_but_band1_wrong[1:4] *= 2
    right_but_band1_wrong[9:] = 0.0
    assert light.bands_missing_hint(right_but_band1_wrong, exp) is None


def test_a_negated_direction_is_one_hint_naming_it_first():
    """On '1 + Y_1,0' a negated direction matched five saved axis alternatives: five hints
    (the student5 walk-through). Now one, the negation first."""
    saved = {"axes:xy-z": EXP * 2, "axes:x-y-z": EXP * 2, "axes:-x-y-z": EXP * 2,
             "axes:yx-z": EXP * 2}
    hs = light.light_hints(EXP * 2, EXP, saved)
    assert len(hs) == 1 and hs[0].key == "axes:-x-y-z", hs
    assert hs[0].text.startswith("your result equals the projection with the direction negated")
    assert "(xy-z)" in hs[0].text and "(yx-z)" in hs[0].text


def test_a_shader_error_names_the_students_path_not_the_grading_copys():
    """A GLSL syntax error read '/…/.cache/prtgrade/slot-0/tree/assignments/shaders/
    prt_diffuse.glsl:21: error: …' in make grade (the student5 walk-through): the path of the
    grader's copy, not the file the student edits."""
    from prtgrade.parts import common
    from prtgrade.sandbox import StepResult

    err = ("prtlab render: error: /tmp/x/.cache/prtgrade/slot-0/tree/assignments/shaders/"
           "prt_diffuse.glsl:21: error: '' :  syntax error, unexpected RETURN")
    msg = common.step_message("render", StepResult(["prtlab"], 2, "", err, 0.1))
    assert "prtlab render: error: assignments/shaders/prt_diffuse.glsl:21: error:" in msg, msg
    assert "slot-0" not in msg


def test_a_write_past_the_end_of_the_light_is_named_as_theirs():
    """k <= coeffs wrote past out's end and scored full marks (the student5 walk-through); the
    framework's guard now stops it (transfer/light.cpp) and the grader names the mistake."""
    from prtgrade.parts import common
    from prtgrade.sandbox import StepResult

    err = ("prtlab project: error in the lesson's code: project_light (the student lesson's code) "
           "wrote past the end of out: out[27] changed, and out has 27 entries (out[k*3 + c] with "
           "k < (order+1)² = 9, c < 3)")
    msg = common.step_message("project", StepResult(["prtlab"], 3, "", err, 0.1))
    assert "Hint: your project_light writes past the end of its output array" in msg, msg
