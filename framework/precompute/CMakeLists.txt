# The precompute driver: one planner (plan.h), the run (precompute.h: diffuse and glossy stages,
# the cache, the replay lesson for --inputs-from) and DIR published as one generation (prtdir/).
add_library(prtlab_precompute STATIC
  plan.cpp
  precompute.cpp
  replay_lesson.cpp
  glossy_stage.cpp
  memory_plan.cpp
)
target_link_libraries(prtlab_precompute PUBLIC
  prtlab_transfer prtlab_glossy prtlab_lights prtlab_prtdir prtlab_scene nlohmann_json::nlohmann_json)

# Driver tests with fake lessons built in the test (no dependency on reference/).
prtlab_add_test(test_precompute
  SOURCES tests/precompute_test.cpp tests/glossy_stage_test.cpp
  LIBS prtlab_precompute)
