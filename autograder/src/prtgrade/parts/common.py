"""Helpers shared by the parts: messages for failed steps, verdict → result details, the
expected arrays (load_expected), and the pictures of a transfer case (shaded_pictures)."""
from __future__ import annotations

import hashlib
import json
import re
import shutil
from pathlib import Path

import numpy as np

from .. import envmaps, images
from ..compare import Verdict, fmt_pair, load_npy
from ..hints import Hint
from ..runner import GraderError
from ..sandbox import CASE_INODES, StepResult, tree_usage

MAX_WORK_BYTES = 512 << 20
MAX_WORK_FILES = CASE_INODES


# Framework checks that stop a student's mistake as an internal error (exit 3): (what the
# output says, the hint that names the mistake in the lesson's terms).
STEP_HINTS = [
    ("the GPU did not finish a frame",
     "your shader never finishes (render/gpu_wait.h stopped it): the line above names the file. "
     "Look for a loop whose counter never advances — for (uint k = 0u; k < coeffs; ++k), the "
     "++k forgotten — or a condition that stays true"),
    ("the GPU device was lost",
     "the GPU driver reset the device while your shader ran: most likely a loop in your shader "
     "never ends (a counter never incremented: for (uint k = 0u; k < coeffs; ++k))"),
    ("interpolate() needs a hit",
     "your transfer_bounce called prev.interpolate() on a sample whose ray escaped: only the "
     "occluded samples (vis.occluded[i] != 0) have a hit — the bounce sums over those alone, "
     "so skip the others (this exit 3 is your code's, not a bug of the framework)"),
]


# Every public case takes the reference under a few seconds: a timeout is a loop that never ends
# (a counter that never advances) or work far beyond the formula's.
TIMEOUT_HINT = ("the reference solution takes a few seconds at most on this case: look for a loop "
                "that never ends (a counter that is never incremented, a wrong condition) or work "
                "repeated far more often than the formula needs (e.g. recursion over bounces)")


# An exception that left a lesson part, as cli/main.cpp prints it (transfer/lesson_guard.h).
LESSON_THREW = re.compile(r"error in the lesson's code: (\w+) \(the \w+ lesson's code\) threw "
                          r"(.+?)(?:: |\n|$)", re.M)


LESSON_WROTE_PAST = re.compile(r"error in the lesson's code: (\w+) \(the \w+ lesson's code\) wrote "
                               r"past the end")


def lesson_threw_hint(out: str) -> str:
    """The hint for an exit 3 whose output says a lesson part threw, or wrote past the end of
    its output (transfer/light.cpp's guard); "" otherwise."""
    w = LESSON_WROTE_PAST.search(out)
    if w:
        return (f"your {w.group(1)} writes past the end of its output array (a loop one k or one "
                f"band too far: k < (order+1)², not ≤): this exit 3 is your code's, not a bug of "
                f"the framework — the line above names the first entry written")
    m = LESSON_THREW.search(out)
    if not m:
        return ""
    return (f"your {m.group(1)} threw {m.group(2)} (an index past the end with .at(), a size "
            f"that is negative or huge, a throw of your own): this exit 3 is your code's, not a "
            f"bug of the framework — the line above gives the exception's message")


# The grading copy's root in a step's output (workspace.Slot.tree: <state>/slot-N/tree/): a
# student edits assignments/…, so paths are shown relative to it.
SLOT_TREE = re.compile(r"(?:/[^\s:'\"]*)?/slot-\d+/tree/")


def step_message(command: str, r: StepResult) -> str:
    msg = f"`prtlab {command}` {r.describe()}"
    tail = SLOT_TREE.sub("", r.tail(1200))
    out = r.tail(100_000)
    hint = next((h for key, h in STEP_HINTS if key in out), "") or lesson_threw_hint(out)
    if r.timed_out and not hint:
        hint = TIMEOUT_HINT
    return (msg + (f"\n--- its output (last lines) ---\n{tail}" if tail else "") +
            (f"\nHint: {hint}" if hint else ""))


def check_work_size(work: Path) -> str:
    files, size = tree_usage([work], MAX_WORK_FILES)
    if files > MAX_WORK_FILES:
        return f"your program left more than {MAX_WORK_FILES} files in its directory (the limit)"
    if size > MAX_WORK_BYTES:
        return f"your program wrote {size >> 20} MiB into its directory (limit {MAX_WORK_BYTES >> 20} MiB)"
    return ""


def run_checked(student, command: str, args: list, work: Path) -> str:
    """Run the student's `prtlab COMMAND ARGS` in work. "" when it exited 0 and stayed within
    MAX_WORK_BYTES and MAX_WORK_FILES; otherwise the message for the student (step_message /
    check_work_size)."""
    r = student.run(command, args, cwd=work)
    if not r.ok:
        return step_message(command, r)
    return check_work_size(work)


def details(v: Verdict, hints: list[Hint] | None = None) -> dict:
    d = {"metrics": dict(v.metrics), "worst": v.worst}
    if hints:
        d["hints"] = [h.text for h in hints]
    return d


def message(v: Verdict, hints: list[Hint]) -> str:
    lines = [v.message]
    for h in hints:
        lines.append(f"Hint: {h.text}")
    if v.worst and not v.ok:
        w = v.worst[0]
        e, g = fmt_pair(w["expected"], w["got"])
        lines.append(f"Worst entry: {w['where']}: expected {e}, got {g} "
                     f"(difference {w['got'] - w['expected']:.3g})")
    return "\n".join(lines)


def load_expected(path: Path) -> np.ndarray:
    """An array of the expected data (what the reference wrote). Unlike a student's file, one
    that is missing or unreadable is the grader's fault: GraderError naming it."""
    a, why = load_npy(path)
    if a is None:
        raise GraderError(f"expected data {path}: {why}")
    return a


def write_env(case_params: dict, d: Path) -> Path:
    return envmaps.write_envmap(case_params["envmap"], Path(d) / "env.exr")


def copy_files(src: Path, dst: Path, names: list[str]) -> None:
    dst.mkdir(parents=True, exist_ok=True)
    for n in names:
        if (src / n).is_file():
            shutil.copyfile(src / n, dst / n)


# Pictures of a transfer case. The outgoing radiance B_v = Σ_k T_vk L_k of every vertex is
# computed here (float64), and a framework render shows it on the case's mesh: the render is
# given B as the first three coefficients of an order-1 "transfer" and a shader of ours that
# returns them (PRTLAB_SHADER_DIR), so neither the student's shader nor the Part 5 answer is
# involved. The renderer interpolates per-vertex values linearly, so the picture is exactly
# what a correct shader would show for that transfer.
PICTURE_SIZE = 256
VERTEX_COLOUR_SHADER = """// written by prtgrade (parts/common.py): shows per-vertex colours, no PRT
vec3 prt_shade_diffuse(uint vertex, uint coeffs) {
  return vec3(prt_transfer(vertex, 0u), prt_transfer(vertex, 1u), prt_transfer(vertex, 2u));
}
"""
GLOSSY_PLACEHOLDER = """// written by prtgrade (parts/common.py): the grader's pictures have no glossy material
vec3 prt_glossy_apply(uint vertex, uint j, uint coeffs) { return vec3(0.0); }
"""


PRT_DIR_FORMAT = "prtlab-dir/2"  # framework/prtdir/prt_dir.h


def list_arrays(d: Path, names, meta: dict | None = None) -> dict:
    """Record the .npy files `names` of the DIR d in meta["files"] as they are on disk now, as
    framework/prtdir/prt_dir.h lists what precompute wrote: shape, dtype, bytes and the SHA-256
    of the whole file (render refuses an array whose listing does not match). meta: d's
    meta.json when None. Writes d/meta.json and returns the new meta. Also used by the fuzz
    corpus (tools/fuzz/fuzz_cases.py) to edit a real DIR's arrays past that check."""
    if meta is None:
        meta = json.loads((d / "meta.json").read_text())
    files = meta.setdefault("files", {})
    for name in names:
        data = (d / name).read_bytes()
        a = np.load(d / name)
        files[name] = {**files.get(name, {}), "shape": list(a.shape), "dtype": a.dtype.str,
                       "bytes": len(data), "sha256": hashlib.sha256(data).hexdigest()}
    (d / "meta.json").write_text(json.dumps(meta, indent=1))
    return meta


def write_prt_dir(d: Path, arrays: dict[str, np.ndarray], keys_from: Path | None) -> None:
    """Write arrays as a precompute DIR that `prtlab render` accepts (prtdir/prt_dir.h): the
    .npy files and a meta.json listing each (list_arrays), and the scene keys of keys_from (the
    meta.json of a real precompute of the same scene: render compares them with the scene it
    is given, and an array without a listed, matching generation is refused)."""
    d.mkdir(parents=True, exist_ok=True)
    for name, a in arrays.items():
        np.save(d / name, a)
    keys = {}
    if keys_from is not None and Path(keys_from).is_file():
        try:
            keys = json.loads(Path(keys_from).read_text()).get("scene_keys", {})
        except (OSError, ValueError):
            keys = {}
    meta = {"format": PRT_DIR_FORMAT, "files": {}, "scene_keys": keys,
            "written_by": "prtgrade (parts/common.py): arrays for a picture, not a precompute"}
    list_arrays(d, arrays, meta)


def render_vertex_colours(binary, colours: np.ndarray, mode: str, work: Path, name: str,
                          size: tuple[int, int] = (PICTURE_SIZE, PICTURE_SIZE),
                          keys_from: Path | None = None):
    """The scene of work/scene.json with per-vertex linear RGB colours [V, 3] → [H, W, 3]
    (what a vertex shader returning those colours renders, interpolated by the rasterizer),
    or None when the step failed: pictures and hints never fail a case. keys_from: the
    meta.json of a real precompute of work/scene.json (write_prt_dir)."""
    d = work / name
    d.mkdir(exist_ok=True)
    (d / "shaders").mkdir(exist_ok=True)
    (d / "shaders" / "prt_diffuse.glsl").write_text(VERTEX_COLOUR_SHADER)
    (d / "shaders" / "prt_glossy.glsl").write_text(GLOSSY_PLACEHOLDER)
    t = np.zeros((colours.shape[0], 4), dtype=np.float32)
    t[:, :3] = colours
    write_prt_dir(d, {f"transfer_{mode}.npy": t, "light.npy": np.zeros((4, 3))}, keys_from)
    out = d / "image.exr"
    r = binary.run("render", ["scene.json", "--prt", d, "--mode", mode, "--out", out,
                              "--width", size[0], "--height", size[1]], cwd=work,
                   env={"PRTLAB_SHADER_DIR": str(d / "shaders")})
    if not r.ok or not out.is_file():
        return None
    try:
        img = envmaps.read_output_exr(out)
    except Exception:  # noqa: BLE001 — no picture, nothing else lost
        return None
    # The student's binary chose the size: one larger than asked for cost the grader 1.4 GB
    # and 11 s of heat map and tone maps at 4096² (test_attacks6.py).
    return img if img.shape == (size[1], size[0], 3) else None


def error_heatmap(got: np.ndarray, ref: np.ndarray) -> tuple[np.ndarray, float]:
    """(magma map [H, W, 3] of max_c |got − ref|, scaled to its own maximum; that maximum as
    a fraction of the brightest reference pixel)."""
    from matplotlib import colormaps

    diff = np.abs(got.astype(np.float64) - ref.astype(np.float64)).max(axis=-1)
    peak = float(diff.max(initial=0.0))
    bright = float(np.abs(ref).max(initial=0.0)) or 1.0
    heat = colormaps["magma"](diff / peak if peak > 0 else diff)[..., :3]
    return heat.astype(np.float32), peak / bright


def shaded_pictures(binary, mode: str, light: np.ndarray, ref_t: np.ndarray, got_t: np.ndarray,
                    work: Path, keys_from: Path | None = None) -> list[tuple[str, str]]:
    """[(label, PNG data URI)]: the reference's and the student's transfer shaded under the
    case's light on the case's mesh, and their difference. [] when a render fails.
    keys_from: as render_vertex_colours."""
    L = np.asarray(light, dtype=np.float64)
    kc = min(ref_t.shape[1], got_t.shape[1], L.shape[0])
    ref_b = ref_t[:, :kc].astype(np.float64) @ L[:kc]
    got_b = got_t[:, :kc].astype(np.float64) @ L[:kc]
    ref_img = render_vertex_colours(binary, ref_b, mode, work, "picture-reference",
                                    keys_from=keys_from)
    got_img = render_vertex_colours(binary, got_b, mode, work, "picture-yours",
                                    keys_from=keys_from)
    if ref_img is None or got_img is None or ref_img.shape != got_img.shape:
        return []
    heat, peak = error_heatmap(got_img, ref_img)
    return [("reference transfer, shaded", images.png_data_uri(images.tonemap(ref_img))),
            ("your transfer, shaded", images.png_data_uri(images.tonemap(got_img))),
            (f"|yours − reference| (white = {peak:.2g} of the brightest reference pixel)",
             images.png_data_uri(heat))]
