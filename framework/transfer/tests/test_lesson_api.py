"""The lesson API's boundary (transfer/lesson.h, "What a lesson may call"): a lesson that calls
framework code which computes something a part asks for must not build.

framework/transfer/tests/cheat_lesson.cpp is compiled once per entry point (one
lesson-check-cheat-<name> target each, excluded from the default build) and linked the way every
lesson is checked: its objects alone against prtlab::lesson_api. Each cheat must fail to link,
with lesson_link_check.sh naming the function; the control lesson, which calls only the API,
must link — so the check can fail both ways.
"""
import os
import re
import subprocess
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[3]
BUILD = Path(os.environ.get("PRTLAB_BUILD", REPO / "build"))

# Target suffix → the function whose name the failure must show (demangled).
CHEATS = {
    "sh_rotation": "prt::ShRotation::ShRotation",          # Part 6 in one call
    "irradiance": "prt::clamped_cosine_factor",            # Part 2's closed form
    "mc_projection": "prt::project_function_mc",           # a projection of the analysis module
    "instructor_variant": "prt::instructor::project_light_exact",  # the reference's Part 1
    "solver": "prt::check_finite",                         # the precompute machinery
    "brute_force": "prt::prt_radiance",                    # the slow reference path
    "light_rotation": "prt::rotate_light_rgb",             # the framework's light rotation
    "light_driver": "prt::extract_lights",                 # the hybrid's extraction driver
}


@pytest.fixture(scope="module")
def builds():
    """ninja's output per target, for the control and every cheat (built in one run)."""
    if not (BUILD / "build.ninja").is_file():
        pytest.skip(f"no build in {BUILD} (make build)")
    targets = ["lesson-check-cheat-control"] + [f"lesson-check-cheat-{c}" for c in CHEATS]
    p = subprocess.run(["ninja", "-C", str(BUILD), "-k", "0", *targets], capture_output=True,
                       text=True, timeout=900)
    out = p.stdout + p.stderr
    failed = {}
    for chunk in re.split(r"(?m)^FAILED: ", out)[1:]:
        name = chunk.split("\n", 1)[0].strip()
        failed[Path(name).name] = chunk
    return failed


def test_the_control_lesson_links(builds):
    assert "lesson-check-cheat-control" not in builds, builds.get("lesson-check-cheat-control")
    assert (BUILD / "framework" / "transfer" / "lesson-check-cheat-control").is_file() or any(
        BUILD.rglob("lesson-check-cheat-control"))


@pytest.mark.parametrize("cheat,symbol", CHEATS.items())
def test_a_lesson_that_calls_the_framework_does_not_build(builds, cheat, symbol):
    target = f"lesson-check-cheat-{cheat}"
    assert target in builds, f"{target} linked: the lesson API lets a part call {symbol}"
    msg = builds[target]
    assert "not part of the lesson API" in msg, msg
    assert symbol in msg, msg
    assert "docs/handout.md#the-lesson-api" in msg, msg
