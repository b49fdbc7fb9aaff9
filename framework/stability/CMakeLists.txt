# The cross-cutting stiff/extreme-case suite (issue 6): high orders, dynamic range, ringing,
# interreflection near albedo 1, degenerate geometry, tiny/large envmaps, NaN guards.
# Uses a plain lesson written in the test (tests/test_lesson.h), not reference/.
prtlab_add_test(test_stability
  SOURCES tests/sh_stability_test.cpp tests/transfer_stability_test.cpp
  LIBS prtlab_analysis prtlab_transfer)
