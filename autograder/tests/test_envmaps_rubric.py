import numpy as np

from prtgrade import cases, envmaps, shmath


def test_exr_roundtrip(tmp_path):
    spec = {"kind": "lobes", "seed": 3, "count": 2, "rotate_deg": [10, 20, 30]}
    p = envmaps.write_envmap(spec, tmp_path / "e.exr")
    img = envmaps.read_exr(p)
    assert img.shape == (32, 64, 3) and img.dtype == np.float32
    assert np.array_equal(img, envmaps.image(spec)) and img.min() > 0


def test_rotated_map_is_the_function_at_inverse_direction():
    spec = {"kind": "lobes", "seed": 5, "count": 3}
    R = shmath.rotation_xyz_deg([30, 40, 50])
    d = np.random.default_rng(0).normal(size=(10, 3))
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    rot = envmaps.radiance({**spec, "rotate_deg": [30, 40, 50]}, d @ R.T)  # at Rω
    assert np.allclose(rot, envmaps.radiance(spec, d))  # L'(Rω) = L(ω)


def test_sh_basis_map_is_positive_and_projects_to_its_coefficient():
    img = envmaps.image({"kind": "sh_basis", "k": 6, "width": 256, "height": 128})
    assert img.min() > 0
    L = shmath.project_latlong(img, 2)[:, 0]
    big = np.argsort(-np.abs(L))[:2]
    assert set(big) == {0, 6}


def _rubric_total() -> float:
    """The parts' points as rubric.toml states them (100 core + the bonuses): the cases of a
    part split its points, so public and hidden rubrics must both add up to this."""
    import tomllib
    from pathlib import Path

    import prtgrade
    doc = tomllib.loads((Path(prtgrade.__file__).parent / "rubric.toml").read_text())
    return sum(p["points"] for p in doc["parts"].values())


def _has_hidden_cases() -> bool:
    import tomllib
    from pathlib import Path

    import prtgrade
    doc = tomllib.loads((Path(prtgrade.__file__).parent / "rubric.toml").read_text())
    return any(p.get("hidden_cases", 0) for p in doc["parts"].values())


def test_rubric_points_and_hidden_cases_are_seeded():
    total = _rubric_total()
    assert total == 140  # 4 core parts × 25 + 4 bonus parts × 10 (interreflection, rotation, glossy, lights)
    pub = cases.build_rubric()
    assert abs(sum(c.points for c in pub.cases) - total) < 1e-9
    assert not any(c.hidden for c in pub.cases)
    h1 = cases.build_rubric(hidden=True, seed=1)
    h1b = cases.build_rubric(hidden=True, seed=1)
    h2 = cases.build_rubric(hidden=True, seed=2)
    assert abs(sum(c.points for c in h1.cases) - total) < 1e-9
    def keys(r):
        return [c.key() for c in r.cases if c.hidden]
    assert keys(h1) == keys(h1b)
    if _has_hidden_cases():  # a student release sets every hidden_cases to 0
        assert keys(h1) != keys(h2) and keys(h1)
    else:
        assert not keys(h1)
    # every public case has a part with a tolerance or thresholds
    for c in pub.cases:
        s = pub.parts[c.part].settings
        assert "rtol" in s or "flip_mean_max" in s or "power_rtol" in s
