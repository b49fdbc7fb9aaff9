"""The Gradescope bundle as Gradescope uses it.

Gradescope unpacks the zip INTO /autograder/source, copies run_autograder to
/autograder/run_autograder, runs setup.sh once (as root) and then run_autograder per upload
(/autograder/submission → /autograder/results/results.json). The end-to-end test lays that out
for real: a temporary folder is bound at /autograder (bubblewrap, as root) and setup.sh and
run_autograder run there unchanged. Two costs are taken from what this checkout already has,
so that the test fits make test: PRTGRADE_STATE points setup.sh's warmup at the grader state
the other tests built (a cold framework build is ~10 min per build on 2 cores; the slot and
reference builds then only re-check), and /autograder/source/.venv starts as a copy of this
checkout's .venv re-pointed at the zip's autograder/ (bootstrap.sh then finds it current;
a fresh pip install took 6 min 49 s here). `make gradescope-check` runs the same zip with no
such help in a clean debootstrapped Debian 12 root (tools/gradescope_check.py).
"""
from __future__ import annotations

import json
import os
import shutil
import stat
import subprocess
import zipfile
from pathlib import Path

import pytest

from prtgrade import gradescope, mutants, sandbox, workspace
from prtgrade.results import check_gradescope_schema

from grade_testutil import REPO, built_binary, has_command

REF = built_binary("prtlab-ref")


def unzip_like_gradescope(z: Path, ag: Path) -> Path:
    """The zip's content into ag/source (modes kept, as unzip does), run_autograder copied
    to ag/run_autograder."""
    src = ag / "source"
    src.mkdir(parents=True)
    with zipfile.ZipFile(z) as zf:
        for info in zf.infolist():
            zf.extract(info, src)
            mode = (info.external_attr >> 16) & 0o777
            if mode:
                os.chmod(src / info.filename, mode)
    shutil.copy2(src / "run_autograder", ag / "run_autograder")
    for d in ("submission", "results"):
        (ag / d).mkdir()
    return src


def test_zip_layout(tmp_path):
    z = gradescope.make_gradescope_zip(tmp_path / "ag.zip", hidden=True, seed=7, root=REPO)
    with zipfile.ZipFile(z) as zf:
        names = zf.namelist()
        assert "setup.sh" in names and "run_autograder" in names
        assert (zf.getinfo("run_autograder").external_attr >> 16) & 0o111
        run = zf.read("run_autograder").decode()
        setup = zf.read("setup.sh").decode()
    assert "--hidden" in run and "PRTGRADE_SEED=7 " in run and "/autograder/submission" in run
    assert "SRC=${PRTGRADE_SOURCE:-/autograder/source}" in run
    # The repository is the zip's root: Gradescope unpacks it into /autograder/source.
    assert "assignments/ALLOWLIST" in names and "tools/bootstrap.sh" in names
    assert any(n.startswith("reference/") for n in names)
    assert "autograder/src/prtgrade/grader.py" in names
    assert not any(n.startswith(("source/", ".git/")) or "/__pycache__/" in n for n in names)
    # The old `chmod 700 "$SRC"` made every student's build fail with Permission denied.
    assert 'chmod 700 "$SRC"\n' not in setup and 'chmod 711 "$SRC"' in setup


def test_run_autograder_ends_the_grade_inside_the_time_limit():
    """run_autograder ran `timeout 2400` on an assignment whose Gradescope limit is 600 s by
    default: Gradescope killed the grade first and the student got "The grader failed" with
    0. Its limit is now the assignment's (--time-limit) and the grade's --deadline ends the
    grade with results.json written TIME_MARGIN_S before it."""
    run = gradescope.scripts(False, 1)["run_autograder"]
    assert "timeout 600 " in run and "--deadline 540" in run
    run = gradescope.scripts(False, 1, time_limit_s=2400)["run_autograder"]
    assert "timeout 2400 " in run and "--deadline 2340" in run
    with pytest.raises(ValueError, match="leaves nothing to grade in"):
        gradescope.scripts(False, 1, time_limit_s=60)


def test_run_autograder_reports_a_misplaced_source(tmp_path):
    script = tmp_path / "run_autograder"
    script.write_text(gradescope.scripts(False, 1)["run_autograder"])
    env = {**os.environ, "PRTGRADE_SOURCE": str(tmp_path / "source" / "source"),
           "PRTGRADE_RESULTS": str(tmp_path / "results")}
    subprocess.run(["bash", str(script)], env=env, check=True, timeout=60)
    doc = json.loads((tmp_path / "results" / "results.json").read_text())
    assert doc["score"] == 0 and "no prtlab repository in" in doc["output"]
    assert "not your fault" in doc["output"]


def _setup_in(tmp_path: Path, env_extra: dict[str, str], packages_extra: str = ""):
    z = gradescope.make_gradescope_zip(tmp_path / "ag.zip", root=REPO)
    src = unzip_like_gradescope(z, tmp_path / "autograder")
    if packages_extra:
        with open(src / "tools" / "debian-packages.txt", "a") as f:
            f.write(packages_extra + "\n")
    r = subprocess.run(["bash", str(src / "setup.sh")], cwd=src, capture_output=True, text=True,
                       env={**os.environ, **env_extra}, timeout=300)
    return src, r


@pytest.mark.skipif(not shutil.which("apt-cache"), reason="not a Debian-based machine")
def test_setup_stops_at_once_on_another_base(tmp_path):
    osr = tmp_path / "os-release"
    osr.write_text('ID=ubuntu\nVERSION_ID="22.04"\nPRETTY_NAME="Ubuntu 22.04.4 LTS"\n')
    src, r = _setup_in(tmp_path, {"PRTGRADE_OS_RELEASE": str(osr)})
    assert r.returncode != 0
    assert "Ubuntu 22.04.4 LTS, not Debian 12" in r.stderr and "Dockerfile" in r.stderr
    assert not (src / ".venv").exists()  # stopped before bootstrap


@pytest.mark.skipif(not shutil.which("apt-cache"), reason="not a Debian-based machine")
def test_setup_names_missing_packages_and_old_tools(tmp_path):
    """Ubuntu 22.04's candidates (cmake 3.22, python 3.10) and a package the base lacks."""
    shim = tmp_path / "shim"
    shim.mkdir()
    (shim / "apt-cache").write_text(
        "#!/bin/sh\n/usr/bin/apt-cache \"$@\" | sed -E "
        "'s/Candidate: 3\\.25[^ ]*/Candidate: 3.22.1-1ubuntu1/; s/Candidate: 3\\.11[^ ]*/Candidate: 3.10.6-1~22.04/'\n")
    (shim / "apt-cache").chmod(0o755)
    src, r = _setup_in(tmp_path, {"PATH": f"{shim}:{os.environ['PATH']}"},
                       packages_extra="prtlab-no-such-package")
    assert r.returncode != 0, r.stdout + r.stderr
    assert "packages not available here: prtlab-no-such-package" in r.stderr, r.stderr
    assert "cmake 3.22.1 < 3.25" in r.stderr and "python3 3.10.6 < 3.11" in r.stderr, r.stderr
    assert not (src / ".venv").exists()


def copy_venv(venv: Path, dest: Path, package_src: Path) -> None:
    """A copy of venv whose editable prtgrade install points at package_src."""
    shutil.copytree(venv, dest, symlinks=True)
    for pth in dest.glob("lib/python3*/site-packages/__editable__*prtgrade*.pth"):
        pth.write_text(f"{package_src}\n")


def _in_autograder_root(ag: Path, command: str, env: dict[str, str], timeout: float):
    """command (bash) as root with ag bound at /autograder and the rest of the host as it is:
    a mount namespace whose root is a tmpfs holding the host's top-level folders."""
    args = ["bwrap", "--cap-add", "ALL", "--dev-bind", "/dev", "/dev", "--proc", "/proc"]
    for e in sorted(os.listdir("/")):
        p = Path("/") / e
        if e in ("dev", "proc", "autograder") or not (p.is_dir() or p.is_symlink()):
            continue
        args += (["--symlink", os.readlink(p), str(p)] if p.is_symlink()
                 else ["--bind", str(p), str(p)])
    args += ["--bind", str(ag), "/autograder", "--chdir", "/autograder/source",
             "--", "bash", "-c", command]
    return subprocess.run(args, env=env, capture_output=True, text=True, timeout=timeout)


@pytest.mark.slow
@pytest.mark.skipif(os.geteuid() != 0, reason="Gradescope runs setup.sh as root; binding "
                    "/autograder needs root")
@pytest.mark.skipif(not sandbox.uses_bwrap(), reason="bubblewrap cannot run here (it lays "
                    "out /autograder)")
@pytest.mark.skipif(not (has_command(REF, "precompute") and has_command(REF, "render")),
                    reason="prtlab-ref with precompute/render not built yet")
@pytest.mark.skipif(not (REPO / ".venv" / ".prtlab-stamp").is_file(), reason="no .venv made by "
                    "tools/bootstrap.sh to start from")
def test_gradescope_end_to_end(tmp_path):
    z = gradescope.make_gradescope_zip(tmp_path / "ag.zip", root=REPO)
    ag = tmp_path / "autograder"
    src = unzip_like_gradescope(z, ag)
    copy_venv(REPO / ".venv", src / ".venv", src / "autograder" / "src")
    state = workspace.state_dir(REPO)  # the other tests' grader state (see the docstring)
    env = {"PATH": "/usr/local/bin:/usr/bin:/bin", "HOME": "/root", "LANG": "C.UTF-8",
           "PRTGRADE_STATE": str(state)}
    r = _in_autograder_root(ag, "bash /autograder/source/setup.sh", env, timeout=1800)
    assert r.returncode == 0, (r.stdout + r.stderr)[-4000:]
    assert stat.S_IMODE(src.stat().st_mode) == 0o711
    assert stat.S_IMODE((src / "reference").stat().st_mode) == 0o700

    def grade(sub: Path) -> dict:
        shutil.rmtree(ag / "submission")
        shutil.copytree(sub, ag / "submission", symlinks=True)
        shutil.rmtree(ag / "results")
        (ag / "results").mkdir()
        r = _in_autograder_root(ag, "/autograder/run_autograder", env, timeout=1800)
        assert r.returncode == 0, (r.stdout + r.stderr)[-4000:]
        doc = json.loads((ag / "results" / "results.json").read_text())
        assert check_gradescope_schema(doc) == [] and doc["tests"], doc
        assert "Sandbox: bubblewrap" in doc["output"], doc["output"]
        assert not [t for t in doc["tests"] if "grader error" in t["output"]], doc
        return doc

    ref = grade(mutants.as_submission(REPO, tmp_path / "ref-sub"))
    # the zip's own grader ran (not this checkout's)
    assert list((src / "autograder" / "src" / "prtgrade" / "__pycache__").glob("grader*.pyc"))
    failed = [f"{t['name']}: {t['output']}" for t in ref["tests"] if t["status"] != "passed"]
    assert not failed, "\n\n".join(failed)
    (tmp_path / "stub-sub").mkdir()
    stub = grade(tmp_path / "stub-sub")
    assert stub["score"] == 0
    assert not any("Permission denied" in t["output"] for t in stub["tests"])
    assert any("not implemented" in t["output"] or "TODO" in t["output"] for t in stub["tests"])
    shutil.rmtree(ag)  # 250 MB with its .venv copy
