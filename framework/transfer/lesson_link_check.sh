#!/bin/sh
# lesson_link_check.sh LESSON LINK-COMMAND... — the linker launcher of lesson-check-LESSON
# (prtlab_add_lesson, framework/transfer/CMakeLists.txt). Runs the link; when it fails because
# the lesson calls a function outside the lesson API, says so in words after the linker's output.
lesson=$1
shift
out=$("$@" 2>&1)
status=$?
[ -n "$out" ] && printf '%s\n' "$out"
[ "$status" -eq 0 ] && exit 0
missing=$(printf '%s\n' "$out" | sed -n "s/.*undefined reference to [\`']\(.*\)'\$/\1/p" | sort -u)
if [ -n "$missing" ]; then
  printf '\nprtlab: the %s lesson calls functions that are not part of the lesson API:\n' "$lesson"
  printf '%s\n' "$missing" | sed 's/^/    /'
  printf '%s\n' "A lesson may call the SH basis (sh/sh.h), the envmap's texels (envmap/envmap.h)," \
    "Part 7's cone helper (lights/cone_texels.h), the types of transfer/lesson.h, PRT_TODO, glm" \
    "and the C++ standard library — nothing that" \
    "computes a part for you (docs/handout.md#the-lesson-api)."
fi
exit "$status"
