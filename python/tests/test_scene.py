"""One scene loader, one settings check (issues 17 and 18): Python reads mesh files as
``primshade render`` does (up="auto", κ over the whole scene, the files' animation posed at
``time``), refuses the settings the CLI refuses, and keeps its namespace to its own names."""
import math
import os

import numpy as np
import pytest

import primshade as ps
from conftest import read_pfm

MODELS = "/usr/share/assimp/models"  # assimp-testmodels (scripts/install-deps.sh)


def sphere_obj(path, dx, r, n=16):
    with open(path, "w") as f:
        for i in range(n + 1):
            th = math.pi * i / n
            for j in range(2 * n):
                ph = 2 * math.pi * j / (2 * n)
                f.write(f"v {dx + r * math.sin(th) * math.cos(ph)} {r * math.cos(th)} {r * math.sin(th) * math.sin(ph)}\n")
        for i in range(n):
            for j in range(2 * n):
                a, b = i * 2 * n + j + 1, i * 2 * n + (j + 1) % (2 * n) + 1
                f.write(f"f {a} {b} {a + 2 * n}\nf {b} {b + 2 * n} {a + 2 * n}\n")
    return str(path)


def needs(path):
    if not os.path.exists(path):
        pytest.skip(f"{path} is not installed (assimp-testmodels)")
    return path


# Issue 18 step 3: a two-file scene is the same picture and the same κ as the CLI's (the
# editor's Export against the CLI: tests/editor/scene_export_test.cpp).
def test_two_file_scene_gives_the_cli_pixels_and_curvature(tmp_path, cli):
    a, b = sphere_obj(tmp_path / "a.obj", 0, 1), sphere_obj(tmp_path / "b.obj", 3, 0.7)
    result = ps.render([a, b], "builtin:comic", size=(96, 64), camera=(40, 20), shading="cpu", gbuffer=True)
    cli("render", a, b, "-s", "builtin:comic", "--size", "96x64", "--camera", "40,20,auto", "--shading", "cpu",
        "-q", "-o", tmp_path / "two.pfm", "--gbuffer-out", tmp_path / "two.exr")
    assert np.array_equal(np.asarray(result.image)[..., :3], read_pfm(tmp_path / "two.pfm"))
    file_gb = ps.read_gbuffer(tmp_path / "two.exr")
    assert np.array_equal(result.gbuffer.curvature, file_gb.curvature)
    # κ R with the whole scene's R (about 2.4), not each sphere's own (1): SPEC §5.
    mesh = ps.load_mesh(a, b)
    assert mesh.curvature.max() > 1.5
    alone = ps.load_mesh(a)
    assert np.mean(mesh.curvature[: alone.vertex_count]) > 1.5 * np.mean(alone.curvature)


def test_up_defaults_to_auto_as_in_the_cli(tmp_path, cli):
    blend = needs(f"{MODELS}/BLEND/Suzanne_248.blend")
    image = ps.render(blend, size=(64, 48), shading="cpu")
    cli("render", blend, "--size", "64x48", "--shading", "cpu", "-q", "-o", tmp_path / "auto.pfm")
    assert np.array_equal(np.asarray(image)[..., :3], read_pfm(tmp_path / "auto.pfm"))
    assert ps.load_scene(blend).up == "z"
    z = ps.render(blend, size=(64, 48), shading="cpu", up="z")
    y = ps.render(blend, size=(64, 48), shading="cpu", up="y")
    assert np.array_equal(np.asarray(image), np.asarray(z)) and not np.array_equal(np.asarray(image), np.asarray(y))
    with pytest.raises(ValueError, match="up"):
        ps.render(blend, size=(64, 48), up="x")


# Issue 17: render(time=...) showed the rest pose where `render --time 1.5` bends the arm.
def test_render_poses_the_files_animation_at_time(tmp_path, cli):
    arm = needs(f"{MODELS}/FBX/huesitos.fbx")
    scene = ps.load_scene(arm)
    assert isinstance(scene, ps.Scene) and scene.animated and scene.duration > 1.5
    bent = ps.render(scene, size=(64, 48), shading="cpu", time=1.5)
    cli("render", arm, "--size", "64x48", "--shading", "cpu", "--time", "1.5", "-q", "-o", tmp_path / "bent.pfm")
    assert np.array_equal(np.asarray(bent)[..., :3], read_pfm(tmp_path / "bent.pfm"))
    rest = ps.render(scene, size=(64, 48), shading="cpu", time=0)
    assert not np.array_equal(np.asarray(rest), np.asarray(bent))
    # The same Scene posed again (the renderer keeps its upload and framing) and from the path.
    again = ps.render(scene, size=(64, 48), shading="cpu", time=1.5)
    assert np.array_equal(np.asarray(again), np.asarray(bent))
    assert np.array_equal(np.asarray(ps.render(arm, size=(64, 48), shading="cpu", time=1.5)), np.asarray(bent))
    assert not np.array_equal(scene.mesh_at(1.5).positions, scene.mesh_at(0).positions)


@pytest.mark.parametrize("options, message", [
    ({"fov": 175}, r"fov 175: the field of view must be 1 to 170 degrees"),
    ({"fov": 0.5}, r"fov 0.5: the field of view must be 1 to 170 degrees"),
    ({"camera": (0, 95)}, r"camera: elevation 95 is outside \[-90, 90\]"),
    ({"camera": (0, 10, 0)}, r"camera: distance 0 must be more than 0 radii"),
    ({"camera": (0, 10, 0.5), "ortho": True}, r"camera: distance 0.5: an orthographic camera .* for a close-up"),
    ({"samples": 3}, r"samples 3: use 1, 4, 9 or 16"),
    ({"coverage_samples": 3}, r"coverage_samples 3"),
    ({"time": float("nan")}, r"time must be a finite number of seconds"),
    ({"light_turn": float("inf")}, r"light_turn must be a finite"),
    ({"size": (0, 32)}, r"size 0x32: each side must be 1 to"),
    ({"size": (8000, 8000), "samples": 16}, r"size 8000x8000 with samples 16 exceeds the limit"),
])
def test_settings_are_checked_as_the_cli_checks_them(options, message):
    with pytest.raises(ps.SettingError, match=message) as caught:
        ps.render(None, **{"size": (32, 24), **options})
    assert isinstance(caught.value, ValueError) and isinstance(caught.value, ps.Error)


def test_namespace_holds_only_primshades_names():
    public = {n for n in dir(ps) if not n.startswith("_")}
    assert public == set(ps.__all__), public ^ set(ps.__all__)
    for leftover in ("np", "os", "math", "threading", "typing", "annotations", "Any", "Sequence", "Iterable"):
        assert not hasattr(ps, leftover), leftover


def test_an_edited_presets_errors_do_not_name_the_preset():
    style = ps.Style.preset("comic")
    with pytest.raises(ps.StyleError) as caught:
        style.layers[0].cutoff = 500
    assert "builtin:comic" not in str(caught.value) and caught.value.file == "<style>"
    assert "cutoff" in str(caught.value)
    with pytest.raises(ps.Error, match=r"unknown preset \"nope\""):
        ps.Style.load("builtin:nope")


# A G-buffer from numpy is checked as a file is: a NaN normal is an error where the pixel is
# covered (coverage > 0) and background where nothing says it is covered (no coverage plane).
def test_nan_normals_are_judged_as_in_a_file(tmp_path):
    normal = np.zeros((4, 4, 3), np.float32)
    normal[..., 2] = 1
    normal[1, 2] = np.nan

    def pfm(name, array):
        with open(tmp_path / name, "wb") as f:
            channels = 1 if array.ndim == 2 else 3
            f.write(b"PF\n" if channels == 3 else b"Pf\n")
            f.write(b"4 4\n-1.0\n")
            f.write(np.flipud(array).astype("<f4").tobytes())

    pfm("normal.pfm", normal)
    ps.read_gbuffer(tmp_path)  # no coverage: background, as renderers write it
    ps.GBuffer(normal)
    pfm("coverage.pfm", np.ones((4, 4), np.float32))
    with pytest.raises(ps.Error, match=r"pixel \(2, 1\): normal N = \(nan, nan, nan\) is not finite"):
        ps.read_gbuffer(tmp_path)
    with pytest.raises(ps.Error, match=r"pixel \(2, 1\): normal N = \(nan, nan, nan\) is not finite"):
        ps.GBuffer(normal, coverage=np.ones((4, 4)))


def test_as_mesh_still_gives_a_mesh(tmp_path):
    a = sphere_obj(tmp_path / "m.obj", 0, 1)
    mesh = ps.as_mesh(a)
    assert isinstance(mesh, ps.Mesh) and mesh.triangle_count == ps.load_mesh(a).triangle_count
    assert isinstance(ps.as_mesh(ps.load_scene(a)), ps.Mesh)
