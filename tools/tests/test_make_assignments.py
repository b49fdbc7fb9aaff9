"""Tests of tools/make_assignments.py: synthetic reference trees, then the real assignments/.

Expected outputs below are written out by hand from the marker rules in the generator's
docstring (and docs/instructor-guide.md), not produced by the generator.
"""
from __future__ import annotations

import importlib.util
import json
import os
import re
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
SCRIPT = REPO / "tools" / "make_assignments.py"

_spec = importlib.util.spec_from_file_location("make_assignments", SCRIPT)
ma = importlib.util.module_from_spec(_spec)
sys.modules["make_assignments"] = ma
_spec.loader.exec_module(ma)


def run(root: Path, *args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, str(SCRIPT), "--root", str(root), *args],
                          capture_output=True, text=True, timeout=60)


def tree(root: Path, files: dict[str, str]) -> Path:
    for rel, text in files.items():
        p = root / rel
        p.parent.mkdir(parents=True, exist_ok=True)
        p.write_text(textwrap.dedent(text).lstrip("\n"), encoding="utf-8")
    return root


CMAKE = """
    # The reference lesson: implements framework/transfer/lesson.h (see reference/README).
    add_library(prtlab_lesson_reference STATIC
      prt/light.cpp
    )
    target_link_libraries(prtlab_lesson_reference PUBLIC prtlab::framework)
    prtlab_add_cli(prtlab-ref prtlab_lesson_reference)
    # BEGIN SOLUTION
    prtlab_add_test(test_lesson_reference SOURCES prt/tests/light_test.cpp
                    LIBS prtlab_lesson_reference)
    # END SOLUTION
"""

LIGHT = """
    // prtlab lesson — Part 1: project the light (docs/handout.md#part-1).
    // You change only the body of project_light.
    #include "transfer/lesson.h"

    #include <cmath>

    namespace prt {
    namespace {
    double helper(double x) { return x; }
    }  // namespace

    void project_light(const EnvMap& env, int order, double* out) {
      for (size_t i = 0; i < env.texel_count(); ++i) {
        // BEGIN SOLUTION
        // HINT: out[k*3 + c] += L_c · Y_k · ΔΩ
        const EnvTexel t = env.texel(i);
        out[0] += t.radiance.x * t.solid_angle;
        // END SOLUTION
      }
    }

    double Foo::weight(int n) const {
      if (n > 0) {
        // BEGIN SOLUTION doc=docs/handout.md#part-2
        return 4.0 * M_PI / n;
        // STUB: return 0.0;
        // END SOLUTION
      }
      return 0.0;
    }

    const Lesson& lesson() {
      static const Lesson table{"reference", project_light};
      return table;
    }
    }  // namespace prt
"""

LIGHT_EXPECTED = """\
// prtlab lesson — Part 1: project the light (docs/handout.md#part-1).
// You change only the body of project_light.
//
// Student copy, generated from reference/prt/light.cpp by tools/make_assignments.py.
// Edit it: replace the 2 TODOs below with your code.
#include "core/todo.h"
#include "transfer/lesson.h"

#include <cmath>

namespace prt {
namespace {
double helper(double x) { return x; }
}  // namespace

void project_light(const EnvMap& env, int order, double* out) {
  for (size_t i = 0; i < env.texel_count(); ++i) {
    PRT_TODO("project_light", "docs/handout.md#part-1");
    // out[k*3 + c] += L_c · Y_k · ΔΩ
  }
}

double Foo::weight(int n) const {
  if (n > 0) {
    PRT_TODO("weight", "docs/handout.md#part-2");
    return 0.0;
  }
  return 0.0;
}

const Lesson& lesson() {
  static const Lesson table{"student", project_light};
  return table;
}
}  // namespace prt
"""

SHADER = """
    #version 450
    // prt_diffuse.glsl — Part 5: the diffuse PRT dot product (docs/handout.md#part-5).
    #include "prt_common.glsl"

    vec3 prt_diffuse(uint vertex) {
      vec3 sum = vec3(0.0);
      // BEGIN SOLUTION
      // HINT: one dot product per colour channel
      for (int k = 0; k < COEFFS; ++k) sum += transfer(vertex, k) * light[k].rgb;
      // STUB: return vec3(0.0);
      // END SOLUTION
      return sum;
    }
"""

SHADER_EXPECTED = """\
#version 450
// prt_diffuse.glsl — Part 5: the diffuse PRT dot product (docs/handout.md#part-5).
//
// Student copy, generated from reference/shaders/prt_diffuse.glsl by tools/make_assignments.py.
// Edit it: replace the 1 TODO below with your code.
#include "prt_common.glsl"

vec3 prt_diffuse(uint vertex) {
  vec3 sum = vec3(0.0);
  // TODO(prt_diffuse): not implemented — see docs/handout.md#part-5
  // one dot product per colour channel
  return vec3(0.0);
  return sum;
}
"""

CMAKE_EXPECTED = """\
# The student lesson: implements framework/transfer/lesson.h (see reference/README).
# GENERATED from reference/CMakeLists.txt by tools/make_assignments.py — do not edit.
add_library(prtlab_lesson_student STATIC
  prt/light.cpp
)
target_link_libraries(prtlab_lesson_student PUBLIC prtlab::framework)
prtlab_add_cli(prtlab prtlab_lesson_student)
"""


@pytest.fixture
def ref(tmp_path: Path) -> Path:
    return tree(tmp_path, {
        "reference/CMakeLists.txt": CMAKE,
        "reference/prt/light.cpp": LIGHT,
        "reference/prt/tests/light_test.cpp": "// a reference test\n",
        "reference/prt/notes.txt": "not a source\n",
        "reference/shaders/prt_diffuse.glsl": SHADER,
        "reference/README.md": "instructors only\n",
    })


def test_generates_the_expected_files(ref: Path):
    files = ma.generate(ref)
    assert sorted(files) == ["assignments/ALLOWLIST", "assignments/CMakeLists.txt",
                             "assignments/HINTS", "assignments/prt/light.cpp",
                             "assignments/shaders/prt_diffuse.glsl"]
    assert files["assignments/HINTS"].splitlines()[-1] == "equations"
    assert files["assignments/prt/light.cpp"] == LIGHT_EXPECTED
    assert files["assignments/shaders/prt_diffuse.glsl"] == SHADER_EXPECTED
    assert files["assignments/CMakeLists.txt"] == CMAKE_EXPECTED
    assert files["assignments/ALLOWLIST"] == (
        "assignments/prt/light.cpp\nassignments/shaders/prt_diffuse.glsl\n")


def test_write_then_check_then_stale(ref: Path):
    assert run(ref, "--check").returncode == 1  # nothing generated yet
    r = run(ref)
    assert r.returncode == 0, r.stderr
    assert (ref / "assignments/prt/light.cpp").read_text() == LIGHT_EXPECTED
    assert not (ref / "assignments/prt/tests").exists()
    r = run(ref, "--check")
    assert r.returncode == 0, r.stdout + r.stderr

    # A second run writes nothing (mtimes stay, so the build does not redo anything).
    mtime = (ref / "assignments/prt/light.cpp").stat().st_mtime_ns
    assert "0 changed" in run(ref).stdout
    assert (ref / "assignments/prt/light.cpp").stat().st_mtime_ns == mtime

    # A hand edit shows up as a unified diff naming the file.
    p = ref / "assignments/prt/light.cpp"
    p.write_text(p.read_text().replace("return 0.0;\n  }", "return 1.0;\n  }"))
    r = run(ref, "--check")
    assert r.returncode == 1
    assert "--- assignments/prt/light.cpp" in r.stdout and "-    return 1.0;" in r.stdout

    # A file without a reference source is stale: reported by --check, removed by a run.
    run(ref)
    (ref / "assignments/prt/old.cpp").write_text("// old\n")
    (ref / "assignments/shaders/sub").mkdir()
    (ref / "assignments/shaders/sub/old.glsl").write_text("// old\n")
    r = run(ref, "--check")
    assert r.returncode == 1
    assert "stale: assignments/prt/old.cpp" in r.stdout
    assert "stale: assignments/shaders/sub/old.glsl" in r.stdout
    assert run(ref).returncode == 0
    assert not (ref / "assignments/prt/old.cpp").exists()
    assert not (ref / "assignments/shaders/sub").exists()
    assert run(ref, "--check").returncode == 0


def test_student_checkout_is_never_touched(tmp_path: Path):
    """Without reference/ (a student release) the generator refuses and deletes nothing."""
    root = tree(tmp_path, {"assignments/prt/light.cpp": "// my work\n",
                           "assignments/ALLOWLIST": "assignments/prt/light.cpp\n"})
    for args in ((), ("--check",)):
        r = run(root, *args)
        assert r.returncode == 2 and "student checkout" in r.stderr
    assert (root / "assignments/prt/light.cpp").read_text() == "// my work\n"


def test_readme_and_scenes_are_left_alone(ref: Path):
    tree(ref, {"assignments/README.md": "hand written\n",
               "assignments/scenes/default.json": "{}\n"})
    assert run(ref).returncode == 0
    assert (ref / "assignments/README.md").read_text() == "hand written\n"
    assert (ref / "assignments/scenes/default.json").exists()
    assert run(ref, "--check").returncode == 0


def gen(text: str, glsl: bool = False) -> str:
    return ma.generate_source("reference/prt/x.cpp", textwrap.dedent(text).lstrip("\n"), glsl)[0]


def gen_error(text: str, glsl: bool = False) -> ma.GenerateError:
    with pytest.raises(ma.GenerateError) as e:
        gen(text, glsl)
    return e.value


def test_explicit_name_and_doc_win():
    out = gen("""
        // header
        #include "core/todo.h"
        void f() {
          // BEGIN SOLUTION name=project_light doc=docs/handout.md#part-1
          x();
          // END SOLUTION
        }
    """)
    assert '  PRT_TODO("project_light", "docs/handout.md#part-1");\n' in out
    assert out.count('#include "core/todo.h"') == 1  # already there: not inserted again


def test_hint_and_stub_keep_order_and_indentation():
    out = gen("""
        // x.cpp — docs/handout.md#part-3
        double g(int n) {
          // BEGIN SOLUTION
          // HINT: first
          //   STUB: double s = 0;
          solution();
          // HINT:
          // STUB: return s;
          // END SOLUTION
        }
    """)
    body = out.split("double g(int n) {\n")[1]
    assert body == ('  PRT_TODO("g", "docs/handout.md#part-3");\n'
                    "  // first\n"
                    "  double s = 0;\n"
                    "  //\n"
                    "  return s;\n"
                    "}\n")
    assert "solution()" not in out


def test_lambda_and_namespace_scope():
    out = gen("""
        // docs/handout.md#part-2
        #include <vector>
        namespace prt {
        static void transfer_unshadowed(const V& v, double* out) {
          parallel_for(n, [&](size_t i) {
            if (ok(i)) {
              // BEGIN SOLUTION
              out[i] = 1;
              // END SOLUTION
            }
          });
        }
        }  // namespace prt
    """)
    assert 'PRT_TODO("transfer_unshadowed", "docs/handout.md#part-2");' in out
    assert out.index('#include <vector>\n\n#include "core/todo.h"\nnamespace prt {') > 0


def test_include_is_sorted_into_the_last_quoted_group():
    out = gen("""
        // docs/handout.md#part-1
        #include "transfer/lesson.h"

        #include <vector>

        #include "a/b.h"
        #include "envmap/envmap.h"
        #include "sh/sh.h"
        void f() {
          // BEGIN SOLUTION
          // END SOLUTION
        }
    """)
    assert ('#include <vector>\n\n#include "a/b.h"\n#include "core/todo.h"\n'
            '#include "envmap/envmap.h"\n#include "sh/sh.h"\nvoid f() {') in out
    assert out.count('#include "core/todo.h"') == 1


def test_include_goes_after_pragma_once_without_includes():
    out = gen("""
        // a header — docs/handout.md#part-6
        #pragma once
        inline void r() {
          // BEGIN SOLUTION
          // END SOLUTION
        }
    """)
    assert '#pragma once\n\n#include "core/todo.h"\ninline void r() {' in out


def test_lesson_name_literal_is_renamed_but_nothing_else():
    out = gen("""
        // table
        // the reference lesson "reference" in a comment stays
        const char* a = "reference";
        const char* b = "reference/prt";
    """)
    assert 'a = "student";' in out and 'b = "reference/prt";' in out
    assert '// the reference lesson "reference" in a comment stays' in out


@pytest.mark.parametrize("text, line, what", [
    ("// h docs/handout.md#part-1\nvoid f() {\n  // BEGIN SOLUTION\n  x();\n}\n",
     3, "never closed"),
    ("// h docs/handout.md#part-1\nvoid f() {\n  x();\n  // END SOLUTION\n}\n",
     4, "END SOLUTION without BEGIN"),
    ("// h docs/handout.md#part-1\nvoid f() {\n  // BEGIN SOLUTION\n  // BEGIN SOLUTION\n"
     "  // END SOLUTION\n  // END SOLUTION\n}\n", 4, "do not nest"),
    ("// h docs/handout.md#part-1\n// BEGIN SOLUTION\nint x = 1;\n// END SOLUTION\n",
     2, "name=<function>"),
    ("// h docs/handout.md#part-1\nvoid f() {\n  // STUB: return;\n}\n", 3, "outside"),
    ("// h docs/handout.md#part-1\nvoid f() {\n  x();  // BEGIN SOLUTION\n}\n",
     3, "stand alone"),
    ("// h docs/handout.md#part-1\nvoid f() {\n  // BEGIN SOLUTION fn=f\n  // END SOLUTION\n}\n",
     3, "bad BEGIN SOLUTION option"),
    ("// h\nvoid f() {\n  // BEGIN SOLUTION\n  // END SOLUTION\n}\n", 3, "handout section"),
    ("// h docs/handout.md#part-1 docs/handout.md#part-2\nvoid f() {\n  // BEGIN SOLUTION\n"
     "  // END SOLUTION\n}\n", 3, "handout section"),
    ("void f() {}\n", 1, "header comment"),
    ("// h docs/handout.md#part-1\ndouble f(int n) {\n  // BEGIN SOLUTION\n  return n;\n"
     "  // END SOLUTION\n}\n", 3, "f() returns a value"),
    ("// h docs/handout.md#part-1\nstatic inline double* f(int n) {\n  // BEGIN SOLUTION\n"
     "  return p;\n  // HINT: no stub\n  // END SOLUTION\n}\n", 3, "returns a value"),
])
def test_errors_name_file_and_line(text: str, line: int, what: str):
    e = gen_error(text)
    assert (e.path, e.line) == ("reference/prt/x.cpp", line)
    assert what in str(e)
    assert str(e).startswith(f"reference/prt/x.cpp:{line}: ")


def test_void_and_stubbed_functions_need_no_stub():
    gen("// h docs/handout.md#part-1\nvoid f(int n) {\n  // BEGIN SOLUTION\n  g(n);\n"
        "  // END SOLUTION\n}\n")
    gen("// h docs/handout.md#part-1\ndouble f(int n) {\n  double s = 0;\n  // BEGIN SOLUTION\n"
        "  s = n;\n  // END SOLUTION\n  return s;  // after the block\n}\n")


def test_member_functions_and_their_return_types():
    out = gen("""
        // docs/handout.md#part-4
        class Bounce {
         public:
          void gather(double* out) const {
            // BEGIN SOLUTION
            out[0] = 1;
            // END SOLUTION
          }
          template <int N>
          static double weight() noexcept {
            // BEGIN SOLUTION
            return 4.0 / N;
            // STUB: return 0.0;
            // END SOLUTION
          }
        };
    """)
    assert 'PRT_TODO("gather", ' in out and 'PRT_TODO("weight", ' in out
    e = gen_error("// docs/handout.md#part-4\nstruct S {\n public:\n  int f() {\n"
                  "    // BEGIN SOLUTION\n    return 1;\n    // END SOLUTION\n  }\n};\n")
    assert e.line == 5 and "f() returns a value" in str(e)


def test_glsl_errors_too():
    e = gen_error("#version 450\n// h docs/handout.md#part-5\nvec3 f() {\n  // BEGIN SOLUTION\n"
                  "  return vec3(1);\n  // END SOLUTION\n}\n", glsl=True)
    assert e.line == 4 and "returns a value" in str(e)
    e = gen_error("#version 450\nvoid main() {}\n", glsl=True)
    assert e.line == 2 and "header comment" in str(e)


def test_cmake_refuses_reference_tests_outside_a_block(tmp_path: Path):
    root = tree(tmp_path, {
        "reference/CMakeLists.txt": "# h\nadd_library(prtlab_lesson_reference STATIC a.cpp)\n"
                                    "prtlab_add_test(t SOURCES prt/tests/a_test.cpp)\n",
        "reference/prt/a.cpp": "// a\n"})
    r = run(root)
    assert r.returncode == 2
    assert "reference/CMakeLists.txt:3: prt/tests/" in r.stderr
    assert not (root / "assignments").exists()  # nothing written on error


def test_non_glsl_file_in_shaders_is_an_error(ref: Path):
    tree(ref, {"reference/shaders/notes.md": "# notes\n"})
    r = run(ref)
    assert r.returncode == 2 and "reference/shaders/notes.md: not a shader" in r.stderr


def test_cmake_executable_rename_is_whole_name_only():
    out = ma.generate_cmake("reference/CMakeLists.txt",
                            "# h\nprtlab_add_cli(prtlab-ref x)\nset(A prtlab-reference)\n")
    assert "prtlab_add_cli(prtlab x)" in out and "set(A prtlab-reference)" in out


def test_output_is_deterministic(ref: Path):
    assert ma.generate(ref) == ma.generate(ref)


def test_strip_code_keeps_offsets_and_hides_braces():
    src = 'a("{", \'}\'); /* { */ b(); // }\n#define X {\nc();\n'
    code = ma.strip_code(src)
    assert len(code) == len(src) and code.count("\n") == src.count("\n")
    assert "{" not in code and "}" not in code and "b();" in code and "c();" in code


# ----------------------------------------------------------------------------------------------
# Hint levels (--hints none|equations|code)

LEVELS_SRC = """
    // x.cpp — docs/handout.md#part-1
    void f(const double* w, double* out) {
      // BEGIN SOLUTION
      // HINT: out_k = Σ_i w_i · Y_k(ω_i)
      // HINT-CODE: out[k] += w[i] * y[k];
      for (int i = 0; i < 4; ++i) out[0] += w[i] * weight_of(i);
      // STUB: out[0] = 0.0;
      // END SOLUTION
    }
"""


@pytest.mark.parametrize("level, kept", [
    ("none", ["  out[0] = 0.0;"]),
    ("equations", ["  // out_k = Σ_i w_i · Y_k(ω_i)", "  out[0] = 0.0;"]),
    ("code", ["  // out_k = Σ_i w_i · Y_k(ω_i)", "  // out[k] += w[i] * y[k];",
              "  out[0] = 0.0;"]),
])
def test_hint_levels_keep_their_lines(level: str, kept: list[str]):
    out = ma.generate_source("reference/prt/x.cpp", textwrap.dedent(LEVELS_SRC).lstrip("\n"),
                             False, level=level)[0]
    body = out.split("void f(const double* w, double* out) {\n")[1].splitlines()
    assert body == ['  PRT_TODO("f", "docs/handout.md#part-1");', *kept, "}"]


def test_the_level_is_recorded_and_check_respects_it(ref: Path):
    assert run(ref, "--hints", "code").returncode == 0
    hints = (ref / "assignments/HINTS").read_text()
    assert [ln for ln in hints.splitlines() if not ln.startswith("#")] == ["code"]
    assert run(ref, "--check").returncode == 0  # the recorded level, not the default
    r = run(ref, "--check", "--hints", "equations")
    assert r.returncode == 1 and "assignments/HINTS" in r.stdout
    assert run(ref).returncode == 0  # a plain regeneration keeps the instructor's choice
    assert (ref / "assignments/HINTS").read_text() == hints
    (ref / "assignments/HINTS").write_text("loads\n")
    r = run(ref, "--check")
    assert r.returncode == 2 and "assignments/HINTS" in r.stderr and "none, equations, code" in r.stderr


def test_a_fresh_tree_defaults_to_equations(ref: Path):
    assert run(ref).returncode == 0
    assert (ref / "assignments/HINTS").read_text().splitlines()[-1] == "equations"


@pytest.mark.parametrize("text, line, what", [
    # issue 15: `// TODO-HINT:` outside a block reached the stub as text
    ("// h docs/handout.md#part-1\n// TODO-HINT: a method\nvoid f() {\n  // BEGIN SOLUTION\n"
     "  g();\n  // END SOLUTION\n}\n", 2, "`TODO-HINT:` looks like a marker"),
    ("// h docs/handout.md#part-1\nvoid f() {\n  // BEGIN SOLUTION\n  // HINT(code): g();\n"
     "  g();\n  // END SOLUTION\n}\n", 4, "`HINT(code):` looks like a marker"),
    ("// h docs/handout.md#part-1\nvoid f() {\n  // HINT-CODE: g();\n}\n", 3,
     "HINT-CODE line outside a SOLUTION block"),
])
def test_marker_lookalikes_are_errors(text: str, line: int, what: str):
    e = gen_error(text)
    assert (e.path, e.line) == ("reference/prt/x.cpp", line) and what in str(e), str(e)


def test_a_hint_that_repeats_the_solution_must_be_marked_code():
    src = """
        // x.cpp — docs/handout.md#part-1
        void f(const Texel& tex, const double* basis, double* acc, int j, int ch) {
          // BEGIN SOLUTION
          // HINT: acc[j*3 + ch] += tex.value[ch] * basis[j] * tex.weight
          acc[j * 3 + ch] += tex.value[ch] * basis[j] * tex.weight;
          // END SOLUTION
        }
    """
    with pytest.raises(ma.GenerateError) as e:  # the statement without its `;`: 24 tokens
        ma.generate_source("reference/prt/x.cpp", textwrap.dedent(src).lstrip("\n"), False,
                           level="equations")
    assert e.value.line == 4 and "repeats 24 tokens" in str(e.value) and "HINT-CODE" in str(e.value)
    # at none the HINT is not kept, so there is nothing to refuse
    ma.generate_source("reference/prt/x.cpp", textwrap.dedent(src).lstrip("\n"), False, level="none")
    out = ma.generate_source("reference/prt/x.cpp", textwrap.dedent(src).lstrip("\n"), False,
                             level="code")[0]
    assert "  // acc[j*3 + ch] += tex.value[ch] * basis[j] * tex.weight\n" in out


def _stub_comment_leaks(level: str) -> list:
    tc = ma._tokencheck()
    files = ma.generate(REPO, level)
    stubs = [r for r in files if r.startswith(("assignments/prt/", "assignments/shaders/"))]
    return tc.check_files([(r, files[r].encode()) for r in stubs], tc.reference_blocks(REPO),
                          stubs=stubs)


def test_default_level_stubs_state_no_solution():
    """Issue 11: at --hints equations (the default) no stub comment holds a statement of its
    part's solution (the release's token check over the stubs' comments). The same check on
    --hints code finds Part 1's accumulation line, so it can fail."""
    if not (REPO / "reference").is_dir():
        pytest.skip("student release: no reference/")
    assert _stub_comment_leaks("equations") == []
    assert _stub_comment_leaks("none") == []
    leaks = _stub_comment_leaks("code")
    assert {(lk.path, lk.block.name) for lk in leaks} >= {
        ("assignments/prt/light_projection.cpp", "project_light")}, leaks


def test_real_stubs_carry_no_marker_text():
    for rel in (REPO / "assignments/ALLOWLIST").read_text().split():
        text = (REPO / rel).read_text(encoding="utf-8")
        assert not re.search(r"\b(TODO-HINT|HINT-CODE|HINT|STUB)\b\s*:", text), rel


# ----------------------------------------------------------------------------------------------
# The real tree


def test_real_assignments_are_up_to_date():
    """assignments/ is exactly what the generator makes from reference/ (else: make assignments)."""
    if not (REPO / "reference").is_dir():
        pytest.skip("student release: no reference/")
    r = run(REPO, "--check")
    assert r.returncode == 0, r.stdout[-4000:] + r.stderr


def test_allowlist_files_exist_and_start_with_their_headers():
    allow = (REPO / "assignments/ALLOWLIST").read_text().splitlines()
    assert allow == sorted(allow) and allow, "ALLOWLIST is sorted and not empty"
    for rel in allow:
        assert re.fullmatch(r"assignments/(prt|shaders)/\S+", rel), rel
        assert (REPO / rel).is_file(), f"{rel} is in ALLOWLIST but does not exist"
    if not (REPO / "reference").is_dir():
        return  # a student release: the student owns these files now, headers included
    for rel in allow:
        lines = (REPO / rel).read_text(encoding="utf-8").splitlines()
        i = 1 if lines[0].startswith("#version") else 0
        assert lines[i].startswith("//"), f"{rel}: no header comment"
        notice = next(n for n, line in enumerate(lines) if line.startswith("// Student copy,"))
        assert all(line.startswith("//") for line in lines[i:notice + 2]), rel
        assert lines[notice] == (f"// Student copy, generated from reference/{rel[12:]} by "
                                 "tools/make_assignments.py."), rel
        ref = REPO / "reference" / rel[len("assignments/"):]
        if ref.is_file():  # the header is the reference file's own header
            assert lines[:notice - 1] == ref.read_text(encoding="utf-8").splitlines()[:notice - 1]


def test_todo_doc_anchors_exist_in_the_handout():
    """Every PRT_TODO / TODO( doc string points at an anchor of docs/handout.md, and that
    part's section names the function the TODO is in."""
    handout = (REPO / "docs/handout.md").read_text(encoding="utf-8")
    parts = re.split(r'<a id="(part-\d+)"></a>', handout)
    sections = dict(zip(parts[1::2], parts[2::2]))
    assert sorted(sections) == [f"part-{n}" for n in range(1, 8)]
    seen = 0
    for rel in (REPO / "assignments/ALLOWLIST").read_text().splitlines():
        text = (REPO / rel).read_text(encoding="utf-8")
        for doc in re.findall(r"docs/handout\.md#([\w-]+)", text):
            assert doc in sections, f"{rel}: docs/handout.md#{doc} is not an anchor of the handout"
        todos = re.findall(r'PRT_TODO\("(\w+)", "docs/handout\.md#([\w-]+)"\)', text)
        todos += re.findall(r"// TODO\((\w+)\): not implemented — see docs/handout\.md#([\w-]+)",
                            text)
        for function, doc in todos:
            seen += 1
            assert re.search(rf"\b{function}\(", sections[doc]), \
                f"{rel}: {doc} of the handout never names {function}()"
    assert seen > 0 or not (REPO / "reference").is_dir()


def _student_binary() -> Path | None:
    build = Path(os.environ.get("PRTLAB_BUILD", REPO / "build"))
    exe = build / "bin" / "prtlab"
    return exe if exe.is_file() else None


def _todo_sites() -> dict[str, tuple[str, str]]:
    """{"assignments/prt/f.cpp:LINE": (function, doc)} for every PRT_TODO in the stubs."""
    sites = {}
    for rel in (REPO / "assignments/ALLOWLIST").read_text().splitlines():
        for no, line in enumerate((REPO / rel).read_text(encoding="utf-8").splitlines(), 1):
            if m := re.search(r'PRT_TODO\("(\w+)", "([^"]+)"\);', line):
                sites[f"{rel}:{no}"] = m.groups()
    return sites


def test_untouched_stubs_run_end_to_end(tmp_path: Path):
    """The generated stubs, unedited, run the whole precompute: one warning per TODO reached,
    every array written with its shape and all zeros; rotate-light warns for Part 6."""
    np = pytest.importorskip("numpy")
    exe = _student_binary()
    scene = REPO / "assignments/scenes/default.json"
    if exe is None or not scene.is_file():
        pytest.skip("needs build/bin/prtlab (PRTLAB_BUILD) and assignments/scenes/default.json")
    if not (REPO / "reference").is_dir() or run(REPO, "--check").returncode != 0:
        pytest.skip("only for the untouched generated stubs (instructor tree)")
    sites = _todo_sites()
    env = {k: v for k, v in os.environ.items() if k != "PRTLAB_TODO_FATAL"}
    out = tmp_path / "prt"
    r = subprocess.run([str(exe), "precompute", str(scene), "--out", str(out), "--no-cache"],
                       cwd=REPO, env=env, capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr
    warned = re.findall(r"prtlab: TODO not implemented: (\w+) \((\S+)\), see (\S+)", r.stderr)
    assert len(warned) == len(set(warned)), "each TODO site warns once"
    for function, site, doc in warned:
        assert sites.get(site) == (function, doc), f"warning for {site} matches no PRT_TODO"
    # precompute runs Parts 1-4 (the light and the three transfer modes) and, the hybrid's lights
    # being "auto" unless a scene says otherwise, Part 7 (no light found: plain PRT); nothing else.
    precompute_parts = {f"docs/handout.md#part-{n}" for n in (1, 2, 3, 4, 7)}
    expected = {s for s, (_, doc) in sites.items() if doc in precompute_parts}
    assert expected, "the stubs have TODOs for Parts 1-4 and 7"
    assert {site for _, site, _ in warned} == expected

    meta = json.loads((out / "meta.json").read_text())
    assert meta["lesson"] == "student"
    k = (meta["order"] + 1) ** 2
    light = np.load(out / "light.npy")
    assert light.shape == (k, 3) and light.dtype == np.float64 and not light.any()
    for mode in meta["modes"]:
        t = np.load(out / f"transfer_{mode}.npy")
        assert t.shape == (meta["vertices"], k) and t.dtype == np.float32, mode
        assert not t.any(), f"{mode}: a stub left a non-zero result"

    r = subprocess.run([str(exe), "rotate-light", str(out / "light.npy"), "--rotate-deg", "0,90,0",
                        "--out", str(tmp_path / "rot.npy")],
                       cwd=REPO, env=env, capture_output=True, text=True, timeout=60)
    assert r.returncode == 0, r.stderr
    part6 = {s for s, (_, doc) in sites.items() if doc == "docs/handout.md#part-6"}
    assert {site for _, site, _ in re.findall(
        r"TODO not implemented: (\w+) \((\S+)\), see (\S+)", r.stderr)} >= part6

    fatal = subprocess.run([str(exe), "precompute", str(scene), "--out", str(tmp_path / "f"),
                            "--no-cache"], cwd=REPO, env={**env, "PRTLAB_TODO_FATAL": "1"},
                           capture_output=True, text=True, timeout=600)
    assert fatal.returncode == 4, fatal.stderr


@pytest.mark.vulkan
def test_untouched_shader_stub_renders_black_with_one_warning(tmp_path: Path):
    """Part 5's generated stub: render warns once per GLSL TODO and the mesh comes out black."""
    exe = _student_binary()
    scene = REPO / "assignments/scenes/default.json"
    if exe is None or not scene.is_file():
        pytest.skip("needs build/bin/prtlab (PRTLAB_BUILD) and assignments/scenes/default.json")
    if not (REPO / "reference").is_dir() or run(REPO, "--check").returncode != 0:
        pytest.skip("only for the untouched generated stubs (instructor tree)")
    image = pytest.importorskip("PIL.Image")
    glsl_sites = {}
    for rel in (REPO / "assignments/ALLOWLIST").read_text().splitlines():
        for no, line in enumerate((REPO / rel).read_text(encoding="utf-8").splitlines(), 1):
            m = re.search(r"// TODO\((\w+)\): not implemented — see (\S+)$", line)
            if m and m.group(2) == "docs/handout.md#part-5":  # the diffuse shader render loads
                glsl_sites[f"{rel}:{no}"] = m.groups()
    assert glsl_sites, "the Part 5 shader stub has a TODO marker"
    env = {k: v for k, v in os.environ.items() if k != "PRTLAB_TODO_FATAL"}
    prt = tmp_path / "prt"
    subprocess.run([str(exe), "precompute", str(scene), "--out", str(prt), "--no-cache"],
                   cwd=REPO, env=env, capture_output=True, text=True, timeout=600, check=True)
    png = tmp_path / "shadowed.png"
    r = subprocess.run([str(exe), "render", str(scene), "--prt", str(prt), "--mode", "shadowed",
                        "--width", "96", "--height", "72", "--out", str(png)],
                       cwd=REPO, env=env, capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    warned = re.findall(r"TODO not implemented: (\w+) \((\S+\.glsl:\d+)\), see (\S+)", r.stderr)
    assert sorted((s, (f, d)) for f, s, d in warned) == sorted(glsl_sites.items())
    pixels = list(image.open(png).convert("RGB").getdata())
    black = sum(p == (0, 0, 0) for p in pixels)
    assert 0.2 * len(pixels) < black < len(pixels), "the mesh is black, the sky is not"
