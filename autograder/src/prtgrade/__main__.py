"""python -m prtgrade {grade,selfcheck,release,gradescope} — see docs/instructor-guide.md."""
from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path


def _rubric_path(a) -> Path | None:
    return Path(a.rubric) if getattr(a, "rubric", None) else None


def _cmd_check_rubric(a) -> int:
    from . import cases
    from .results import fmt_points

    path = Path(a.file) if a.file else None
    warnings = cases.rubric_check.check(cases.load_rubric(path), cases.rubric_source(path)[1])
    pub, hid = cases.build_rubric(path=path), cases.build_rubric(path=path, hidden=True)
    print(f"{pub.source}: ok — core {fmt_points(pub.total)}, bonus {fmt_points(pub.bonus_total)}")
    for pid, part in pub.parts.items():
        n_pub = sum(c.part == pid for c in pub.cases)
        n_hid = sum(c.part == pid for c in hid.cases) - n_pub
        print(f"  {pid:15s} {fmt_points(part.points):>6s}{' bonus' if part.bonus else '      '}"
              f"  {n_pub} public + {n_hid} hidden cases  {part.title}")
    for w in warnings:
        print(f"warning: {w}")
    return 0


def seed_argument(seed: int | None) -> int | None:
    """--seed, else $PRTGRADE_SEED (run_autograder's: a command line is readable by every uid
    through /proc where the fallback has no PID namespace, root's environment is not), else
    None (the rubric's default)."""
    if seed is not None:
        return seed
    env = os.environ.get("PRTGRADE_SEED", "").strip()
    return int(env) if env else None


def _cmd_grade(a) -> int:
    from . import cases, gradebook, late, lms
    from .batch import grade_batch, rewrite
    from .grader import grade_submission

    a.seed = seed_argument(a.seed)
    parts = a.parts.split(",") if a.parts else None
    rubric = cases.build_rubric(hidden=a.hidden, seed=a.seed, path=_rubric_path(a), parts=parts)
    if a.deadline is not None and not a.deadline > 0:
        print(f"--deadline: {a.deadline} is not a positive number of seconds", file=sys.stderr)
        return 2
    kw = dict(hidden=a.hidden, seed=a.seed, jobs=a.jobs, parts=parts, keep=a.keep,
              rubric_path=_rubric_path(a), deadline_s=a.deadline)
    binary = Path(a.binary).resolve() if a.binary else None  # steps run in case folders
    if binary is not None and not (binary.is_file() and os.access(binary, os.X_OK)):
        print(f"--binary: {a.binary} is not an executable file", file=sys.stderr)
        return 2
    out = Path(a.out)
    try:
        when = late.parse_time(a.submitted_at) if a.submitted_at else None
    except ValueError as e:
        print(f"--submitted-at: {e}", file=sys.stderr)
        return 2
    subs = [Path(s) for s in a.submission]
    identities = None
    if a.gradescope_export:
        try:
            exported = lms.read_gradescope_export(Path(a.gradescope_export), out / "_export")
        except lms.ExportError as e:
            print(e, file=sys.stderr)
            return 2
        subs += [e.folder for e in exported]
        identities = [{"key": e.key, **e.identity()} for e in exported]
        if a.submission:
            print("give either submissions or --gradescope-export, not both", file=sys.stderr)
            return 2
    if not subs:
        print("nothing to grade: give submissions or --gradescope-export", file=sys.stderr)
        return 2

    def say(sub, run, dest) -> None:
        print(f"{sub}: {run.score_line()} → {dest}/results.json, {dest}/report.html", flush=True)
        if a.verbose:
            for t in run.tests:
                print(f"  [{'PASS' if t.passed else 'FAIL'}] {t.name}\n      " +
                      t.output.replace("\n", "\n      "))

    batch = len(subs) > 1 or a.parallel > 1 or identities or gradebook.exists(out) or a.gradebook
    if not batch:  # one submission, no gradebook: straight into --out (the Gradescope route)
        meta = Path(a.metadata) if a.metadata else subs[0].resolve().parent / "submission_metadata.json"
        who: list[str] = []
        if when is None and rubric.late is not None and meta.is_file():
            info = late.gradescope_metadata(meta)
            when, who = info["submitted_at"], info["who"]
        run = grade_submission(subs[0], out, student_binary=binary, **kw)
        if rubric.late is not None:
            late.apply(run, rubric.late, when, who)
            rewrite(run, out)
        say(subs[0], run, out)
    else:
        try:
            grade_batch(subs, out, parallel=a.parallel, student_binary=binary,
                        identities=identities, submitted_at=when,
                        on_done=lambda row, dest: say(row.submission, row.run, dest), **kw)
        except gradebook.GradebookError as e:
            print(e, file=sys.stderr)
            return 2
        print(f"gradebook: {out / 'summary.csv'}")
    if a.keep:
        from . import workspace
        print(f"work directories kept: {workspace.state_dir(workspace.repo_root())}/run-*/")
    return 0


def _cmd_export(a) -> int:
    from . import lms

    try:
        path = lms.write_export(Path(a.gradebook), Path(a.out), a.format, a.column)
    except lms.ExportError as e:
        print(e, file=sys.stderr)
        return 2
    print(f"{a.format}: {path}")
    return 0


def _cmd_similarity(a) -> int:
    from . import similarity

    try:
        rep = similarity.run(subs=[Path(s) for s in a.submission], out=Path(a.out),
                             export=Path(a.gradescope_export) if a.gradescope_export else None,
                             with_reference=a.with_reference, top=a.top)
    except similarity.SimilarityError as e:
        print(e, file=sys.stderr)
        return 2
    print(f"{len(rep.pairs)} pairs compared (advisory: read the code before concluding "
          f"anything) → {a.out}/similarity.html, {a.out}/similarity.csv")
    for p in rep.pairs[:5]:
        print(f"  {p.score:5.2f}  {p.a} ~ {p.b}")
    return 0


def _cmd_selfcheck(a) -> int:
    from . import cases, workspace
    from .grader import grade_submission
    from .progress import CaseProgress

    root = workspace.repo_root()
    out = Path(a.out or root / "out" / "grade")
    parts = [p for arg in a.part for p in arg.split(",") if p] or None
    rubric = cases.build_rubric(path=_rubric_path(a), parts=parts)  # a bad --part: exit 2
    progress = CaseProgress(len(rubric.cases))
    run = grade_submission(root, out, hidden=False, jobs=a.jobs, root=root,
                           rubric_path=_rubric_path(a), parts=parts,
                           on_stage=progress.stage, on_case=progress.case)
    seconds = progress.close()
    for t in run.tests:  # cases that never ran (a build that failed) fail with the reason
        if t.number not in progress.reported:
            progress.case(t)
    print(run.output)
    print(f"Details: {out / 'report.html'}  ({seconds:.1f} s)")
    return 0


def _cmd_warmup(a) -> int:
    """Build the reference and the stub template and fill the expected-data cache."""
    from . import cases, workspace
    from .expected import Expected

    root = workspace.repo_root()
    log: list[str] = []
    for i in range(max(1, a.slots)):  # one per --parallel worker
        slot = workspace.Slot(root, i)
        with slot.locked():
            slot.prepare(log)
    exp = Expected(root)
    for c in cases.build_rubric(hidden=a.hidden, seed=a.seed, path=_rubric_path(a)).cases:
        exp.get(c)
    print(f"warm: {exp.dir}")
    return 0


def _cmd_release(a) -> int:
    from .release import ReleaseError, make_release

    try:
        make_release(Path(a.out), ref=a.ref)
    except ReleaseError as e:
        print(f"prtgrade release: {e}", file=sys.stderr)
        return 2
    return 0


def _cmd_gradescope(a) -> int:
    from .gradescope import make_gradescope_zip

    try:
        make_gradescope_zip(Path(a.out), hidden=a.hidden, seed=a.seed,
                            time_limit_s=a.time_limit)
    except ValueError as e:
        print(f"--time-limit: {e}", file=sys.stderr)
        return 2
    return 0


RUBRIC_HELP = ("grade with this rubric.toml instead of the packaged one (a course's rubric "
               "kept outside the repository)")


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="prtgrade", description="prtlab autograder")
    sub = p.add_subparsers(dest="cmd", required=True)
    g = sub.add_parser("grade", help="grade submissions (dir or zip) into --out")
    g.add_argument("submission", nargs="*",
                   help="a repository, its assignments/ folder, a zip of either, or a flat upload")
    g.add_argument("--gradescope-export", default=None, metavar="ZIP_OR_DIR",
                   help="grade every submission of Gradescope's submission export; rows are "
                        "named by student ID and carry names, emails and submission times")
    g.add_argument("--gradebook", action="store_true",
                   help="one submission into OUT/<name>/ and OUT's gradebook (automatic when "
                        "OUT already holds one, or with several submissions)")
    g.add_argument("--submitted-at", default=None, metavar="ISO8601",
                   help="submission time for the late penalty ([late] in the rubric), e.g. "
                        "2027-03-02T10:15:00+01:00")
    g.add_argument("--metadata", default=None,
                   help="Gradescope's submission_metadata.json (default: the one beside the "
                        "submission, as in /autograder): submission time for the late penalty")
    g.add_argument("--out", required=True)
    g.add_argument("--hidden", action="store_true",
                   help="add the hidden cases (fixed and random): use it when grading for marks")
    g.add_argument("--seed", type=int, default=None,
                   help="seed of the hidden cases (default: $PRTGRADE_SEED, else the rubric's)")
    g.add_argument("--jobs", type=int, default=1, help="cases run at once within a submission")
    g.add_argument("--deadline", type=float, default=None, metavar="SECONDS",
                   help="the most one submission's grade may take, build included: steps are "
                        "cut and cases not run past it, and results.json is written in time "
                        "(Gradescope's run_autograder: its time limit less 60 s)")
    g.add_argument("--parallel", type=int, default=1,
                   help="submissions graded at once, each in its own build slot")
    g.add_argument("--parts", default="",
                   help="comma-separated part ids (default: all enabled parts); in a gradebook "
                        "folder only these columns are updated")
    g.add_argument("--keep", action="store_true",
                   help="keep the per-case work directories (inputs, the student's outputs) "
                        "under the state folder's run-*/ and print where")
    g.add_argument("--rubric", default=None, help=RUBRIC_HELP)
    g.add_argument("--binary", default=None,
                   help="grade this already built prtlab instead of building the submission")
    g.add_argument("-v", "--verbose", action="store_true")
    g.set_defaults(fn=_cmd_grade)
    s = sub.add_parser(
        "selfcheck", help="the public rubric on this working tree (make grade)",
        description="Build this working tree's assignments/ in the grading copy and grade it "
                    "with the public cases, printing each case as it finishes; the report "
                    "goes to OUT/report.html and OUT/results.json.",
        epilog="make grade runs this; make grade PART=light grades one part (PART=a,b several).")
    from .rubric_check import PART_ORDER

    s.add_argument("--part", action="append", default=[], metavar="NAME",
                   help=f"grade only this part (repeat it, or NAME,NAME; ids: "
                        f"{', '.join(PART_ORDER)}); default: every enabled part")
    s.add_argument("--out", default=None,
                   help="where results.json and report.html go (default: out/grade)")
    s.add_argument("--jobs", type=int, default=2, help="cases graded at once (default: 2)")
    s.add_argument("--rubric", default=None, help=RUBRIC_HELP)
    s.set_defaults(fn=_cmd_selfcheck)
    w = sub.add_parser("warmup", help="build everything and precompute the expected data")
    w.add_argument("--hidden", action="store_true")
    w.add_argument("--seed", type=int, default=None)
    w.add_argument("--slots", type=int, default=1,
                   help="build this many slots (for grade --parallel P: P slots)")
    w.add_argument("--rubric", default=None, help=RUBRIC_HELP)
    w.set_defaults(fn=_cmd_warmup)
    r = sub.add_parser("release", help="write the student repository of a commit to OUT")
    r.add_argument("out")
    r.add_argument("--ref", default="HEAD",
                   help="the commit to release (git archive of it, never the working tree)")
    r.set_defaults(fn=_cmd_release)
    z = sub.add_parser("gradescope", help="write the Gradescope autograder zip")
    z.add_argument("out")
    z.add_argument("--hidden", action="store_true")
    z.add_argument("--seed", type=int, default=None)
    z.add_argument("--time-limit", type=int, default=600, metavar="SECONDS",
                   help="the assignment's time limit on Gradescope (default 600, Gradescope's "
                        "own): the grade ends and writes results.json 60 s before it")
    z.set_defaults(fn=_cmd_gradescope)
    e = sub.add_parser("export", help="the gradebook as a CSV for Canvas or Moodle")
    e.add_argument("gradebook", help="a grading folder (its summary.json)")
    e.add_argument("--out", required=True)
    e.add_argument("--format", choices=("canvas", "moodle", "csv"), default="csv")
    e.add_argument("--column", default="prtlab",
                   help="the grade column: Canvas: the assignment's header as Canvas exports "
                        "it, e.g. 'PRT (123456)'; Moodle: the grade item's name")
    e.set_defaults(fn=_cmd_export)
    m = sub.add_parser("similarity", help="advisory similarity report over the lesson files")
    m.add_argument("submission", nargs="*")
    m.add_argument("--gradescope-export", default=None, metavar="ZIP_OR_DIR")
    m.add_argument("--out", required=True)
    m.add_argument("--with-reference", action="store_true",
                   help="also compare every submission with the reference solution")
    m.add_argument("--top", type=int, default=20, help="pairs shown with their code")
    m.set_defaults(fn=_cmd_similarity)
    c = sub.add_parser("check-rubric", help="validate a rubric.toml and list its parts")
    c.add_argument("file", nargs="?", default=None, help="default: the packaged rubric.toml")
    c.set_defaults(fn=_cmd_check_rubric)
    a = p.parse_args(argv)
    from .rubric_check import RubricError

    try:
        return a.fn(a)
    except RubricError as e:
        print(e, file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
