"""Every step gets PRTLAB_GPU_TIMEOUT_S well inside its own limit (runner.GPU_TIMEOUT_S): a
shader whose frame never ends is then stopped by prtlab, which names the shader
(render/gpu_wait.h), before the grader's kill, which could only say "timed out"."""
from pathlib import Path

from prtgrade import runner


def test_steps_get_a_gpu_timeout_inside_their_limit(tmp_path):
    exe = tmp_path / "prtlab"
    exe.write_text('#!/bin/sh\necho "gpu=$PRTLAB_GPU_TIMEOUT_S"\n')
    exe.chmod(0o755)
    b = runner.Binary(Path(exe), trusted=True, lesson="reference")
    # render: 180 s step, so the cap of 30 s; rotate-light: 30 s step, half of it
    assert "gpu=30\n" == b.run("render", [], tmp_path).stdout
    assert "gpu=15\n" == b.run("rotate-light", [], tmp_path).stdout
    # a caller's own value wins
    r = b.run("render", [], tmp_path, env={"PRTLAB_GPU_TIMEOUT_S": "7"})
    assert r.stdout == "gpu=7\n"


def test_the_stopped_frame_is_explained_in_the_lessons_terms():
    from prtgrade.parts.common import step_message
    from prtgrade.sandbox import StepResult

    err = ("prtlab: error: the GPU did not finish a frame within 30 s (PRTLAB_GPU_TIMEOUT_S): the "
           "frame ran the lesson's shader /s/slot-1/tree/assignments/shaders/prt_diffuse.glsl — …\n")
    msg = step_message("render", StepResult(["prtlab", "render"], 3, "", err, 31.0))
    assert "assignments/shaders/prt_diffuse.glsl" in msg and "/slot-1/" not in msg
    assert "Hint: your shader never finishes" in msg and "++k" in msg
