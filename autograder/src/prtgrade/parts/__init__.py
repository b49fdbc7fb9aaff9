"""One module per rubric part. Each provides
  prepare(case, dir)              write the case's inputs (deterministic: envmaps, scenes)
  expected(case, ref, dir)        run the reference on those inputs into dir (trusted)
  grade(case, part, student, exp_dir, work_dir) -> (passed, message, details)
"""
from . import glossy, light, lights, rotation, shader, transfer

MODULES = {
    "light": light,
    "unshadowed": transfer,
    "shadowed": transfer,
    "interreflected": transfer,
    "shader": shader,
    "rotation": rotation,
    "glossy": glossy,
    "lights": lights,
}
