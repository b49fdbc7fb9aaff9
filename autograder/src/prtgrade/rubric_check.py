"""rubric.toml's schema, checked strictly: every key known, every value typed and in range,
every scene and envmap a case names defined, the core parts adding up to meta.total.

Errors read like the scene parser's (framework/scene/scene_json.cpp): the file, the key's path,
what is wrong with the offending value —
  rubric.toml: parts.light.pionts: unknown key "pionts" (expected one of: bonus, enabled, ...)
  rubric.toml: cases.interreflected[0] ("sphere in an open box").scene: unknown scene "open_box"
    (did you mean "open-box"? scenes: open-box, sphere, sphere-on-plane, torus)
All errors of a file are collected and raised together as one RubricError (exit 2 in the CLI).
"""
from __future__ import annotations

import datetime as dt
import difflib
import math
from typing import Any, Callable

from . import scenes
from .shbasis import sh_count

PART_ORDER = ("light", "unshadowed", "shadowed", "interreflected", "shader", "rotation", "glossy",
              "lights")
DEFAULT_TOTAL = 100.0
MAX_ORDER, MAX_SAMPLES, MAX_BOUNCES = 30, 1_000_000, 64  # the scene parser's limits

FLIP_KEYS = ("flip_mean_max", "flip_p99_max", "psnr_min")
# Tolerances each part's module reads (parts/*.py index them directly, so all are required).
PART_SETTINGS = {"light": ("rtol",), "unshadowed": ("rtol",), "shadowed": ("rtol",),
                 "interreflected": ("rtol",), "shader": FLIP_KEYS, "rotation": ("rtol",),
                 "glossy": ("rtol",) + FLIP_KEYS,
                 "lights": ("power_rtol", "energy_rtol", "direction_tol_deg")}
PART_COMMON = ("title", "points", "bonus", "enabled", "hidden_cases")
# Parts that cases.hidden_cases() can draw random cases for.
RANDOM_HIDDEN = ("light", "unshadowed", "shadowed", "interreflected", "rotation", "glossy",
                 "lights")

SHADER_MODES = ("unshadowed", "shadowed")
ENVMAP_KEYS = {"constant": ({"rgb"}, set()), "sh_basis": ({"k"}, {"rgb"}),
               "lobes": ({"seed"}, {"count"}), "suns": ({"rgb"}, {"suns"})}
ENVMAP_FIELDS = {"rgb", "k", "seed", "count", "suns"}  # the keys some kinds use and others not
MAX_SUN_RADIUS_DEG = 30.0
LIGHTS_SETTINGS = ("auto", 0, 1, 2, 3, 4)  # a lights case's "lights": precompute's --lights
ENVMAP_COMMON = {"kind", "rotate_deg", "width", "height"}


class RubricError(ValueError):
    """Bad rubric: .file, .errors = [(key path, what)]. str() gives one line per error."""

    def __init__(self, file: str, errors: list[tuple[str, str]]):
        self.file, self.errors = file, errors
        super().__init__("\n".join(f"{file}: {k}: {w}" if k else f"{file}: {w}" for k, w in errors))


def _is_num(v) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)


def _is_int(v) -> bool:
    return isinstance(v, int) and not isinstance(v, bool)


def _describe(v) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, str):
        return f'the string "{v}"'
    if isinstance(v, dict):
        return "a table"
    if isinstance(v, list):
        return f"an array of {len(v)}"
    return repr(v)


def _choices(value: str, options) -> str:
    near = difflib.get_close_matches(value, list(options), n=1, cutoff=0.6)
    hint = f'did you mean "{near[0]}"? ' if near else ""
    return f"({hint}expected one of: {', '.join(sorted(options))})"


class _Checker:
    def __init__(self) -> None:
        self.errors: list[tuple[str, str]] = []
        self.warnings: list[str] = []

    def fail(self, key: str, what: str) -> None:
        self.errors.append((key, what))

    def table(self, v, key: str, required=(), optional=()) -> bool:
        if not isinstance(v, dict):
            self.fail(key, f"expected a table, got {_describe(v)}")
            return False
        allowed = set(required) | set(optional)
        for k in v:
            if k not in allowed:
                self.fail(f"{key}.{k}" if key else k, f'unknown key "{k}" {_choices(k, allowed)}')
        for k in required:
            if k not in v:
                self.fail(key, f'missing key "{k}"')
        return True

    def number(self, v, key: str, lo=-math.inf, hi=math.inf, lo_open=False) -> bool:
        if not _is_num(v):
            self.fail(key, f"expected a number, got {_describe(v)}")
            return False
        if v < lo or v > hi or (lo_open and v == lo):
            rng = f"({lo}, {hi}]" if lo_open else f"[{lo}, {hi}]"
            self.fail(key, f"must be in {rng}, got {v!r}")
            return False
        return True

    def integer(self, v, key: str, lo: int, hi: int | float = math.inf) -> bool:
        if not _is_int(v):
            self.fail(key, f"expected an integer, got {_describe(v)}")
            return False
        if v < lo or v > hi:
            self.fail(key, f"must be in [{lo}, {hi}], got {v}")
            return False
        return True

    def boolean(self, v, key: str) -> None:
        if not isinstance(v, bool):
            self.fail(key, f"expected true or false, got {_describe(v)}")

    def string(self, v, key: str) -> bool:
        if not isinstance(v, str) or not v.strip():
            self.fail(key, f"expected a non-empty string, got {_describe(v)}")
            return False
        return True

    def vec3(self, v, key: str, lo=-math.inf) -> None:
        if not (isinstance(v, list) and len(v) == 3 and all(_is_num(x) for x in v)):
            self.fail(key, f"expected an array of 3 numbers, got {_describe(v)}")
        elif any(x < lo for x in v):
            self.fail(key, f"every value must be >= {lo}, got {v}")

    def datetime(self, v, key: str) -> None:
        if not isinstance(v, dt.datetime) or v.tzinfo is None:
            self.fail(key, "expected a date and time with its UTC offset, e.g. "
                           f"2027-03-01T23:59:00+01:00, got {_describe(v)}")


def _check_envmap(c: _Checker, v, key: str) -> None:
    if not c.table(v, key, required=("kind",), optional=ENVMAP_COMMON | ENVMAP_FIELDS):
        return
    kind = v.get("kind")
    if kind not in ENVMAP_KEYS:
        if "kind" in v:
            c.fail(f"{key}.kind", f'unknown envmap kind {_describe(kind)} '
                                  f'{_choices(str(kind), ENVMAP_KEYS)} (envmaps.py)')
        return
    req, opt = ENVMAP_KEYS[kind]
    for k in v:
        if k not in ENVMAP_COMMON | req | opt and k in ENVMAP_FIELDS:
            c.fail(f"{key}.{k}", f'not used by envmap kind "{kind}" (its keys: '
                                 f'{", ".join(sorted(ENVMAP_COMMON | req | opt))})')
    for k in req:
        if k not in v:
            c.fail(key, f'missing key "{k}" (envmap kind "{kind}")')
    if "rgb" in v:
        c.vec3(v["rgb"], f"{key}.rgb", lo=0.0)
    if "rotate_deg" in v:
        c.vec3(v["rotate_deg"], f"{key}.rotate_deg")
    if "k" in v:
        c.integer(v["k"], f"{key}.k", 0, sh_count(MAX_ORDER) - 1)
    if "seed" in v:
        c.integer(v["seed"], f"{key}.seed", 0)
    if "count" in v:
        c.integer(v["count"], f"{key}.count", 1, 64)
    for k in ("width", "height"):
        if k in v:
            c.integer(v[k], f"{key}.{k}", 2, 4096)
    if "suns" in v:
        _check_suns(c, v["suns"], f"{key}.suns")


def _check_suns(c: _Checker, v, key: str) -> None:
    if not isinstance(v, list):
        c.fail(key, f"expected an array of sun tables, got {_describe(v)}")
        return
    for i, sun in enumerate(v):
        k = f"{key}[{i}]"
        if not c.table(sun, k, required=("elevation", "azimuth", "radius", "rgb"),
                       optional=("limb",)):
            continue
        if "limb" in sun:
            c.number(sun["limb"], f"{k}.limb", 0.0, 0.9)
        c.number(sun["elevation"], f"{k}.elevation", -90.0, 90.0)
        c.number(sun["azimuth"], f"{k}.azimuth", -360.0, 360.0)
        c.number(sun["radius"], f"{k}.radius", 0.0, MAX_SUN_RADIUS_DEG, lo_open=True)
        c.vec3(sun["rgb"], f"{k}.rgb", lo=0.0)


def _check_scene(c: _Checker, v, key: str) -> None:
    if c.string(v, key) and v not in scenes.SCENES:
        c.fail(key, f'unknown scene "{v}" {_choices(v, scenes.SCENES)} (scenes.py)')


def _order(c, v, key):
    c.integer(v, key, 0, MAX_ORDER)


def _samples(c, v, key):
    c.integer(v, key, 1, MAX_SAMPLES)


def _seed(c, v, key):
    c.integer(v, key, 0)


def _mode(c, v, key):
    if c.string(v, key) and v not in SHADER_MODES:
        c.fail(key, f'unknown mode "{v}" {_choices(v, SHADER_MODES)}')


def _lights_setting(c, v, key):
    if not ((isinstance(v, str) or _is_int(v)) and v in LIGHTS_SETTINGS):
        c.fail(key, f'expected "auto" or an integer 0..4, got {_describe(v)}')


# A checker's result (some say whether the value passed) is not used here: object, not None.
FIELD: dict[str, Callable[[_Checker, Any, str], object]] = {
    "envmap": _check_envmap, "scene": _check_scene, "order": _order, "samples": _samples,
    "seed": _seed, "mode": _mode,
    "bounces": lambda c, v, k: c.integer(v, k, 1, MAX_BOUNCES),
    "rotate_deg": lambda c, v, k: c.vec3(v, k),
    "count": lambda c, v, k: c.integer(v, k, 1, 64),
    "apply_order": _order,
    "hidden": lambda c, v, k: c.boolean(v, k),
    "name": lambda c, v, k: c.string(v, k),
    "lights": lambda c, v, k: _lights_setting(c, v, k),
}
_TRANSFER = (("name", "scene", "order", "samples"), ("seed", "envmap", "hidden"))
_RENDER = (("name", "scene", "mode", "order", "samples", "envmap"), ("seed", "hidden"))
CASE_KEYS = {  # part → (required, optional)
    "light": (("name", "envmap", "order"), ("hidden",)),
    "unshadowed": _TRANSFER, "shadowed": _TRANSFER,
    "interreflected": (_TRANSFER[0], _TRANSFER[1] + ("bounces",)),
    "shader": _RENDER,
    "rotation": (("name", "envmap", "order", "rotate_deg"), ("hidden",)),
    "glossy:product": (("name", "kind", "seed", "order", "count"), ("apply_order", "hidden")),
    "glossy:render": (_RENDER[0] + ("kind",), _RENDER[1]),
    "lights": (("name", "envmap"), ("lights", "hidden")),
}


def _check_case(c: _Checker, part: str, case, key: str) -> None:
    if not isinstance(case, dict):
        c.fail(key, f"expected a table, got {_describe(case)}")
        return
    if isinstance(case.get("name"), str):
        key = f'{key} ("{case["name"]}")'
    schema = part
    if part == "glossy":
        kind = case.get("kind")
        if kind not in ("product", "render"):
            c.fail(f"{key}.kind", f"expected \"product\" or \"render\", got {_describe(kind)}"
                   if "kind" in case else 'missing key "kind" ("product" or "render")')
            return
        schema = f"glossy:{kind}"
    required, optional = CASE_KEYS[schema]
    if not c.table(case, key, required, optional):
        return
    for k, v in case.items():
        if k in FIELD and k in set(required) | set(optional):
            FIELD[k](c, v, f"{key}.{k}")
    if schema == "glossy:product" and _is_int(case.get("apply_order")) and \
            _is_int(case.get("order")) and case["apply_order"] > case["order"]:
        c.fail(f"{key}.apply_order", f"must be <= order ({case['order']}), got {case['apply_order']}")


def _check_late(c: _Checker, v, key: str = "late") -> None:
    if not c.table(v, key, required=("deadline", "per_day"),
                   optional=("max_penalty", "grace_minutes", "extensions")):
        return
    if "deadline" in v:
        c.datetime(v["deadline"], f"{key}.deadline")
    if "per_day" in v:
        c.number(v["per_day"], f"{key}.per_day", 0.0)
    if "max_penalty" in v:
        c.number(v["max_penalty"], f"{key}.max_penalty", 0.0)
    if "grace_minutes" in v:
        c.number(v["grace_minutes"], f"{key}.grace_minutes", 0.0, 7 * 24 * 60)
    ext = v.get("extensions", {})
    if not isinstance(ext, dict):
        c.fail(f"{key}.extensions", f"expected a table of student → deadline, got {_describe(ext)}")
    else:
        for who, when in ext.items():
            c.datetime(when, f'{key}.extensions."{who}"')


def check(doc: dict, file: str = "rubric.toml") -> list[str]:
    """Raise RubricError listing every problem of the parsed rubric doc; return warnings
    (things that are allowed but probably not meant)."""
    c = _Checker()
    c.table(doc, "", optional=("meta", "parts", "cases", "late"))
    meta = doc.get("meta", {})
    total = DEFAULT_TOTAL
    if c.table(meta, "meta", optional=("title", "default_seed", "total")):
        if "title" in meta:
            c.string(meta["title"], "meta.title")
        if "default_seed" in meta:
            c.integer(meta["default_seed"], "meta.default_seed", 0)
        if "total" in meta and c.number(meta["total"], "meta.total", 0.0, lo_open=True):
            total = float(meta["total"])
    if "late" in doc:
        _check_late(c, doc["late"])
    parts = doc.get("parts", {})
    cases = doc.get("cases", {})
    if not c.table(parts, "parts", optional=PART_ORDER):
        parts = {}
    if not c.table(cases, "cases", optional=PART_ORDER):
        cases = {}
    if not parts and not c.errors:
        c.fail("parts", "no [parts.<id>] table: nothing to grade")
    core: list[tuple[str, float]] = []
    for pid, p in parts.items():
        key = f"parts.{pid}"
        if pid not in PART_ORDER or not c.table(p, key, ("title", "points"),
                                                PART_COMMON + PART_SETTINGS[pid]):
            continue
        for s in PART_SETTINGS[pid]:
            if s not in p:
                c.fail(key, f'missing key "{s}" (the tolerance parts/{pid}.py compares with)')
        if "title" in p:
            c.string(p["title"], f"{key}.title")
        for b in ("bonus", "enabled"):
            if b in p:
                c.boolean(p[b], f"{key}.{b}")
        pts = p.get("points")
        if "points" in p and c.number(pts, f"{key}.points", 0.0):
            if abs(pts * 100 - round(pts * 100)) > 1e-6:
                c.fail(f"{key}.points", f"must be a multiple of 0.01 (cases are split in "
                                        f"hundredths), got {pts!r}")
        for s in ("rtol", "flip_mean_max", "flip_p99_max", "power_rtol", "energy_rtol"):
            if s in p:
                c.number(p[s], f"{key}.{s}", 0.0, 1.0, lo_open=True)
        if "direction_tol_deg" in p:
            c.number(p["direction_tol_deg"], f"{key}.direction_tol_deg", 0.0, 10.0, lo_open=True)
        if "psnr_min" in p:
            c.number(p["psnr_min"], f"{key}.psnr_min", 0.0, 200.0)
        n_random = p.get("hidden_cases", 0)
        if "hidden_cases" in p and c.integer(n_random, f"{key}.hidden_cases", 0, 100):
            if n_random and pid not in RANDOM_HIDDEN:
                c.fail(f"{key}.hidden_cases", f"part {pid} has no random hidden cases; add fixed "
                                              f"[[cases.{pid}]] tables with hidden = true instead")
        if p.get("enabled", True) is False:
            continue
        listed = cases.get(pid, []) if isinstance(cases.get(pid, []), list) else []
        public = [x for x in listed if isinstance(x, dict) and not x.get("hidden", False)]
        n_any = len(listed) + (n_random if _is_int(n_random) else 0)
        if _is_num(pts) and pts > 0 and n_any == 0:
            c.fail(key, f"{pts:g} points but no case: add [[cases.{pid}]] tables or "
                        f"hidden_cases, or set enabled = false")
        elif n_any and not public:
            c.warnings.append(f"{file}: {key}: no public case: `make grade` and the student "
                              "release do not exercise this part (graded with --hidden only)")
        if _is_num(pts) and pts == 0:
            c.warnings.append(f"{file}: {key}: 0 points: its cases give feedback only")
        if _is_num(pts) and not p.get("bonus", False):
            core.append((pid, float(pts)))
    for pid, listed in cases.items():
        key = f"cases.{pid}"
        if pid not in PART_ORDER:
            continue
        if pid not in parts:
            c.fail(key, f"cases for a part with no [parts.{pid}] table")
        if not isinstance(listed, list):
            c.fail(key, f"expected [[{key}]] tables, got {_describe(listed)}")
            continue
        seen: dict[str, int] = {}
        for i, case in enumerate(listed):
            _check_case(c, pid, case, f"{key}[{i}]")
            name = case.get("name") if isinstance(case, dict) else None
            if isinstance(name, str):
                if name in seen:
                    c.fail(f"{key}[{i}].name", f'duplicate case name "{name}" (also {key}[{seen[name]}])')
                seen.setdefault(name, i)
    core_sum = round(sum(p for _, p in core), 6)
    if core and not c.errors and abs(core_sum - total) > 1e-6:
        terms = " + ".join(f"{pid} {p:g}" for pid, p in core)
        c.fail("parts", f"the core (non-bonus, enabled) parts add up to {core_sum:g} ({terms}), "
                        f"but meta.total is {total:g}"
                        + ("" if "total" in meta else " (the default)")
                        + ": change their points or set meta.total")
    if c.errors:
        raise RubricError(file, c.errors)
    return c.warnings
