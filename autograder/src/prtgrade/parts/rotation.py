"""Part 6: rotating the light's bands 1–2 (`prtlab rotate-light`), compared with the
reference's rotation of the same reference light (`prtlab-ref rotate-light`: the reference
lesson's bands 1–2, the framework's ShRotation for the others — the student binary has no way
to rotate bands 1–2 but its own).
Hints: what R⁻¹ instead of R, band 2 left alone, bands 1–2 unrotated or zero would give. The
R⁻¹ array comes from Python's least-squares rotation (shmath.rotate_sh_fit, instructor-only),
so all of them are computed at expected-data time, once the R version reproduces the
reference, and saved with the expected data (alternatives.npz, hints.save_alternatives).
Band 1's index mistakes (a window off by one, band 1 taken for (x, y, z)) need only R and the
light: hints.band1_index_alternatives computes them at grading time, from shipped modules."""
from __future__ import annotations

from pathlib import Path

import numpy as np

from .. import hints, shbasis
from ..compare import compare_arrays, load_npy
from .common import copy_files, details, load_expected, message, run_checked, write_env

LABELS = ("coefficient", "channel")


def _angles(case) -> str:
    return ",".join(f"{a:g}" for a in case.params["rotate_deg"])


def prepare(case, d: Path) -> None:
    write_env(case.params, d)


def expected(case, ref, d: Path) -> None:
    ref.run("project", ["env.exr", "--order", case.params["order"], "--out", "light.npy"], cwd=d)
    ref.run("rotate-light", ["light.npy", "--rotate-deg", _angles(case), "--out", "rotated.npy"],
            cwd=d)
    light, exp = load_expected(d / "light.npy"), load_expected(d / "rotated.npy")
    hints.save_alternatives(d, alternative_arrays(case, light, exp))


TEXTS = {
    "zero": "bands 1–2 are zero: rotate_sh_bands12 is not implemented yet",
    "inverse": "your bands 1–2 are rotated by R⁻¹ instead of R (or R instead of R⁻¹): "
               "L'(ω) = L(R⁻¹ω) — check the transpose/inverse",
    "band2-unrotated": "band 1 is right but band 2 is not rotated",
    "unrotated": "bands 1–2 are returned unrotated (copied from the input)",
}


def alternative_arrays(case, light: np.ndarray, exp: np.ndarray) -> dict[str, np.ndarray]:
    """{key: what the mistake gives}; {} when Python's rotation does not reproduce the
    reference's exp. Needs shmath (the reference side only)."""
    from .. import shmath  # instructor-only: not in a student release

    order = int(case.params["order"])
    R = shbasis.rotation_xyz_deg(case.params["rotate_deg"])
    if hints.rel_err(shmath.rotate_sh_fit(light, R, order), exp) > 1e-8:
        return {}
    inv = shmath.rotate_sh_fit(light, R.T, order)
    inv[9:] = exp[9:]
    band1_only = exp.copy()
    band1_only[4:9] = light[4:9]
    unrotated = exp.copy()
    unrotated[1:9] = light[1:9]
    zero = exp.copy()
    zero[1:9] = 0.0
    return {"zero": zero, "inverse": inv, "band2-unrotated": band1_only, "unrotated": unrotated}


def grade(case, part, student, exp_dir: Path, work: Path):
    copy_files(exp_dir, work, ["light.npy"])
    failed = run_checked(student, "rotate-light",
                         ["light.npy", "--rotate-deg", _angles(case), "--out", "rotated.npy"], work)
    if failed:
        return False, failed, {}
    exp = load_expected(exp_dir / "rotated.npy")
    got, err = load_npy(work / "rotated.npy")
    v = compare_arrays(got, exp, rtol=part.settings["rtol"], what="rotated.npy", dtype="float64",
                       labels=LABELS, load_error=err)
    hs = (diagnose(case, exp_dir, got, exp) if got is not None and not v.ok and not v.structural
          else [])
    return v.ok, message(v, hs), details(v, hs)


def diagnose(case, exp_dir: Path, got: np.ndarray, exp: np.ndarray) -> list[hints.Hint]:
    """The hints for a wrong rotated.npy: the saved alternatives (TEXTS) and band 1's index
    mistakes (hints.BAND1_TEXTS), matched to round-off (1e-6: every one is exact arithmetic
    on the same light)."""
    alts = hints.load_alternatives(exp_dir)
    band1 = hints.band1_index_alternatives(load_expected(exp_dir / "light.npy"), exp,
                                           shbasis.rotation_xyz_deg(case.params["rotate_deg"]))
    return hints.diagnose(got, exp, alternatives=[(k, alts[k], TEXTS[k]) for k in TEXTS
                                                  if k in alts] +
                          [(k, a, hints.BAND1_TEXTS[k]) for k, a in band1.items()], alt_tol=1e-6)
