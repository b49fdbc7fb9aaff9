#!/usr/bin/env python3
"""A class in one run: 50 synthetic submissions graded by `prtgrade grade --parallel P`.

    make class-bench                      (P = 2, the hidden cases, a fresh state directory)
    .venv/bin/python tools/class_bench.py --parallel 2 --out out/class-bench [--count 50]

Builds the class under OUT/subs/ (one folder per student, the shape of a repository's
assignments/):
  reference-NN     the reference solution (autograder/mutants.as_submission)
  mutant-<name>    each mutant of autograder/mutants/mutants.toml: ONE known mistake
  stub-NN          the untouched stubs of assignments/
  hostile-*        a build error, a hang in Part 1, a NaN in Part 1, a Part 1 that writes
                   128 MiB and forks before computing the right answer, one that writes a
                   300 MiB file (past the sandbox's 256 MiB per-file limit), an empty upload
then times `prtgrade warmup --hidden --slots P` (the one-time build: what a Gradescope image
does in setup.sh, docs/instructor-guide.md) and `prtgrade grade OUT/subs/* --hidden
--parallel P`, sampling once a second the resident memory of the whole process tree and, every
10 s, the size of the state directory ($PRTGRADE_STATE = OUT/state).

Every gradebook row is checked against what its submission must score (summary.json):
  reference  every part full marks;    mutant  the parts in its `fails` lose points, every
  other part keeps full marks;         stub, build error, empty  0 in every part;
  hang / NaN / writes-too-much in Part 1  "light" loses, the rest full;   writes-and-forks
  full marks (the sandbox contains it; it must not cost the other students anything).
Writes OUT/class_bench.json (figures, load average, every row's verdict) and exits 1 if a row
is wrong. Not part of `make test` (about an hour on a 2-core machine).
"""
from __future__ import annotations

import argparse
import json
import os
import shutil
import subprocess
import sys
import threading
import time
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(REPO / "autograder" / "src"))

from prtgrade import mutants  # noqa: E402

LIGHT = "assignments/prt/light_projection.cpp"
HOSTILE_BODIES = {
    # name: (text inserted at the top of project_light's body, parts that must lose points)
    "hang": ("for (volatile int spin = 0;; spin = spin + 1) {}\n", ["light"]),
    "nan": ("out[0] = 0.0 / 0.0 * env.texel_count();\n  return;\n", ["light"]),
    # 128 MiB in /tmp (half the sandbox's per-file limit) and 8 sleepers left behind: contained,
    # so it keeps its marks and costs the others nothing
    "writes-and-forks": (
        "{ std::FILE* f = std::fopen(\"/tmp/prtlab-hostile.bin\", \"wb\");\n"
        "    static char block[1 << 20];\n"
        "    for (int i = 0; f && i < 128; ++i) std::fwrite(block, 1, sizeof block, f);\n"
        "    if (f) std::fclose(f);\n"
        "    for (int i = 0; i < 8; ++i) if (fork() == 0) { sleep(600); _exit(0); } }\n", []),
    # 300 MiB in one file: past the per-file limit (sandbox.Limits.file_size, 256 MiB), so the
    # step is killed by SIGXFSZ and Part 1 is lost with that message
    "writes-too-much": (
        "{ std::FILE* f = std::fopen(\"/tmp/prtlab-hostile.bin\", \"wb\");\n"
        "    static char block[1 << 20];\n"
        "    for (int i = 0; f && i < 300; ++i) std::fwrite(block, 1, sizeof block, f);\n"
        "    if (f) std::fclose(f); }\n", ["light"]),
}


def make_class(out: Path, count: int) -> dict[str, dict]:
    """OUT/subs/<name>/assignments/... and {name: {"kind", "fails"}}."""
    subs = out / "subs"
    shutil.rmtree(subs, ignore_errors=True)
    subs.mkdir(parents=True)
    expect: dict[str, dict] = {}
    ms = mutants.load_mutants(REPO)
    for m in ms:
        mutants.as_submission(REPO, subs / f"mutant-{m.name}", m)
        expect[f"mutant-{m.name}"] = {"kind": "mutant", "fails": m.fails}
    for name, (body, fails) in HOSTILE_BODIES.items():
        d = subs / f"hostile-{name}"
        mutants.as_submission(REPO, d)
        f = d / LIGHT
        text = f.read_text()
        anchor = "void project_light(const EnvMap& env, int order, double* out) {\n"
        assert anchor in text, "project_light's signature moved"
        text = text.replace(anchor, anchor + "  " + body, 1)
        text = "#include <cstdio>\n#include <unistd.h>\n" + text
        f.write_text(text)
        expect[d.name] = {"kind": "hostile", "fails": fails}
    d = subs / "hostile-build-error"
    mutants.as_submission(REPO, d)
    (d / LIGHT).write_text("this is not C++ {\n")
    expect[d.name] = {"kind": "zero", "fails": ["*"]}
    (subs / "hostile-empty").mkdir()
    expect["hostile-empty"] = {"kind": "zero", "fails": ["*"]}
    n_left = count - len(expect)
    n_stub = max(1, n_left // 4)
    for i in range(n_stub):
        d = subs / f"stub-{i:02d}" / "assignments"
        shutil.copytree(REPO / "assignments", d,
                        ignore=shutil.ignore_patterns("scenes", "README.md", "CMakeLists.txt"))
        expect[f"stub-{i:02d}"] = {"kind": "zero", "fails": ["*"]}
    # At least two reference rows, whatever --count: with 41 mutants, 4 hostile and 3 zero
    # rows a class of 50 has 2 left, and a few more mutants would leave none (the class then
    # grows past --count; the figures are per submission).
    for i in range(max(2, count - len(expect))):
        mutants.as_submission(REPO, subs / f"reference-{i:02d}")
        expect[f"reference-{i:02d}"] = {"kind": "reference", "fails": []}
    return expect


class Sampler(threading.Thread):
    """Peak RSS of a process tree (1 s) and peak size of a directory (10 s)."""

    def __init__(self, root_pid: int, state: Path):
        super().__init__(daemon=True)
        self.root, self.state = root_pid, state
        self.peak_rss = 0
        self.peak_disk = 0
        self.stop = threading.Event()

    def tree_rss(self) -> int:
        children: dict[int, list[int]] = {}
        rss: dict[int, int] = {}
        for p in Path("/proc").iterdir():
            if not p.name.isdigit():
                continue
            try:
                stat = (p / "stat").read_text()
                fields = stat[stat.rindex(")") + 2:].split()
                children.setdefault(int(fields[1]), []).append(int(p.name))
                rss[int(p.name)] = int(fields[21]) * os.sysconf("SC_PAGE_SIZE")
            except (OSError, ValueError, IndexError):
                continue
        total, todo = 0, [self.root]
        while todo:
            pid = todo.pop()
            total += rss.get(pid, 0)
            todo.extend(children.get(pid, []))
        return total

    def du(self) -> int:
        r = subprocess.run(["du", "-sb", str(self.state)], capture_output=True, text=True)
        return int(r.stdout.split()[0]) if r.returncode == 0 and r.stdout else 0

    def run(self):
        tick = 0
        while not self.stop.wait(1.0):
            self.peak_rss = max(self.peak_rss, self.tree_rss())
            if tick % 10 == 0:
                self.peak_disk = max(self.peak_disk, self.du())
            tick += 1
        self.peak_disk = max(self.peak_disk, self.du())


def timed(cmd: list[str], env: dict, state: Path, log: Path) -> dict:
    t0 = time.monotonic()
    with open(log, "w") as f:
        p = subprocess.Popen(cmd, env=env, stdout=f, stderr=subprocess.STDOUT, cwd=REPO)
        s = Sampler(p.pid, state)
        s.start()
        rc = p.wait()
        s.stop.set()
        s.join()
    return {"command": " ".join(cmd), "rc": rc, "seconds": time.monotonic() - t0,
            "peak_rss_bytes": s.peak_rss, "peak_state_bytes": s.peak_disk,
            "load_average_after": os.getloadavg()}


def verdict(row: dict, want: dict) -> str:
    """"" if the row is what the submission must score, else what is wrong."""
    parts = row.get("parts", {})
    if not parts:
        return "" if want["kind"] == "zero" else "no parts graded"
    bad = []
    for pid, p in parts.items():
        full = p["score"] >= p["max"] - 1e-9
        must_fail = want["fails"] == ["*"] or pid in want["fails"]
        if want["kind"] == "zero" and p["score"] != 0:
            bad.append(f"{pid} {p['score']}/{p['max']} (expected 0)")
        elif want["kind"] != "zero" and must_fail and full:
            bad.append(f"{pid} kept full marks")
        elif want["kind"] != "zero" and not must_fail and not full:
            bad.append(f"{pid} {p['score']}/{p['max']} (expected full marks)")
    return "; ".join(bad)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--out", default=str(REPO / "out" / "class-bench"))
    ap.add_argument("--parallel", type=int, default=2)
    ap.add_argument("--jobs", type=int, default=1)
    ap.add_argument("--count", type=int, default=50)
    a = ap.parse_args()
    out = Path(a.out).resolve()
    out.mkdir(parents=True, exist_ok=True)
    state = out / "state"
    shutil.rmtree(state, ignore_errors=True)
    state.mkdir()
    expect = make_class(out, a.count)
    env = dict(os.environ, PRTGRADE_STATE=str(state))
    py = sys.executable
    report: dict = {"submissions": len(expect), "parallel": a.parallel, "jobs": a.jobs,
                    "cpus": os.cpu_count(), "load_average_start": os.getloadavg()}
    report["warmup"] = timed([py, "-m", "prtgrade", "warmup", "--hidden", "--slots", str(a.parallel)],
                             env, state, out / "warmup.log")
    graded = out / "graded"
    shutil.rmtree(graded, ignore_errors=True)
    names = sorted(expect)
    report["grade"] = timed([py, "-m", "prtgrade", "grade", *[str(out / "subs" / n) for n in names],
                             "--out", str(graded), "--hidden", "--parallel", str(a.parallel),
                             "--jobs", str(a.jobs)], env, state, out / "grade.log")
    g = report["grade"]
    g["submissions_per_hour"] = 3600.0 * len(expect) / g["seconds"]
    doc = json.loads((graded / "summary.json").read_text())
    rows = {r["name"]: r for r in (doc if isinstance(doc, list) else doc.get("rows", []))}
    checks = {}
    for n in names:
        row = rows.get(n)
        checks[n] = {"kind": expect[n]["kind"], "score": row.get("score") if row else None,
                     "problem": "no gradebook row" if row is None else verdict(row, expect[n])}
    report["rows"] = checks
    report["rows_correct"] = sum(1 for c in checks.values() if not c["problem"])
    (out / "class_bench.json").write_text(json.dumps(report, indent=2) + "\n")
    print(json.dumps({k: report[k] for k in ("submissions", "parallel", "rows_correct")} |
                     {"grade_seconds": g["seconds"], "submissions_per_hour": g["submissions_per_hour"],
                      "warmup_seconds": report["warmup"]["seconds"]}))
    for n, c in checks.items():
        if c["problem"]:
            print(f"WRONG {n}: {c['problem']}")
    return 0 if report["rows_correct"] == len(expect) else 1


if __name__ == "__main__":
    sys.exit(main())
