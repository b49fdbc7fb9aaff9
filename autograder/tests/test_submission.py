import zipfile

import pytest

from prtgrade.submission import SubmissionError, collect

ALLOW = ["assignments/prt/light_projection.cpp", "assignments/shaders/prt_diffuse.glsl"]


def make_repo(root):
    (root / "assignments/prt").mkdir(parents=True)
    (root / "assignments/shaders").mkdir(parents=True)
    (root / "assignments/prt/light_projection.cpp").write_text("// mine\n")
    (root / "assignments/shaders/prt_diffuse.glsl").write_text("// shader\n")
    (root / "assignments/prt/evil.cpp").write_text("// not allowlisted\n")
    (root / "framework").mkdir()
    (root / "framework/sh.cpp").write_text("// tampered framework\n")


def test_repo_and_assignments_dir(tmp_path):
    make_repo(tmp_path / "repo")
    for sub in (tmp_path / "repo", tmp_path / "repo" / "assignments"):
        c = collect(sub, ALLOW, tmp_path / "s")
        assert set(c.files) == set(ALLOW) and not c.missing


def test_zip_with_top_folder_and_traversal(tmp_path):
    make_repo(tmp_path / "repo")
    z = tmp_path / "sub.zip"
    with zipfile.ZipFile(z, "w") as zf:
        for p in (tmp_path / "repo").rglob("*"):
            if p.is_file():
                zf.write(p, "student-repo/" + str(p.relative_to(tmp_path / "repo")))
        zf.writestr("../../escape.txt", "x")
    c = collect(z, ALLOW, tmp_path / "s")
    assert c.files["assignments/prt/light_projection.cpp"] == b"// mine\n"
    assert not (tmp_path / "escape.txt").exists() and not (tmp_path.parent / "escape.txt").exists()


def test_flat_upload_and_missing(tmp_path):
    (tmp_path / "up").mkdir()
    (tmp_path / "up/light_projection.cpp").write_text("// flat\n")
    c = collect(tmp_path / "up", ALLOW, tmp_path / "s")
    assert list(c.files) == [ALLOW[0]] and c.missing == [ALLOW[1]]


def test_symlinks_are_refused(tmp_path):
    make_repo(tmp_path / "repo")
    f = tmp_path / "repo/assignments/prt/light_projection.cpp"
    f.unlink()
    f.symlink_to("/etc/passwd")
    c = collect(tmp_path / "repo", ALLOW, tmp_path / "s")
    assert ALLOW[0] in c.missing and any("symbolic link" in n for n in c.notes)


def test_not_a_zip(tmp_path):
    (tmp_path / "x.txt").write_text("hi")
    with pytest.raises(SubmissionError):
        collect(tmp_path / "x.txt", ALLOW, tmp_path / "s")


def test_notes_on_a_zips_entries_are_printable_and_few(tmp_path):
    """The notes on refused zip entries name them, and reach the instructor's terminal
    (`prtgrade grade -v`) and results.json: an entry named with ESC sequences could erase
    lines there and print a forged score, and 3 000 refused entries gave 3 000 lines of
    feedback. Names come back with control characters as U+FFFD, and the refusals after the
    first 20 as one count."""
    make_repo(tmp_path / "repo")
    z = tmp_path / "sub.zip"
    with zipfile.ZipFile(z, "w") as zf:
        for p in (tmp_path / "repo").rglob("*"):
            if p.is_file():
                zf.write(p, str(p.relative_to(tmp_path / "repo")))
        zf.writestr("../\x1b[1A\x1b[2K[PASS] 100/100\x07.txt", "x")
        for i in range(3000):
            zf.writestr(f"../many/{i}.txt", "x")
    c = collect(z, ALLOW, tmp_path / "s")
    text = "\n".join(c.notes)
    assert "[PASS] 100/100" in text and not any(ch in text for ch in "\x1b\x07"), repr(text)
    assert len(c.notes) <= 25 and "2981 more" in text, c.notes[-3:]
    assert c.files["assignments/prt/light_projection.cpp"] == b"// mine\n"
