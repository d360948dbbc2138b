"""primshade.render through the headless renderer (Mesa's llvmpipe in CI), render -> shade,
meshes from arrays, contact sheets."""
import numpy as np
import pytest

import primshade as ps


@pytest.fixture(scope="module")
def scene():
    return ps.default_scene()


def test_render_matches_the_cli_and_returns_its_gbuffer(tmp_path, scene, cli):
    from conftest import read_pfm

    result = ps.render(scene, "builtin:two-tone", size=(96, 64), gbuffer=True, aovs=True, shading="cpu")
    image = result.image
    assert image.shape == (64, 96, 4) and image.dtype == np.float32 and result.backend == "cpu"
    cli("render", "-s", "builtin:two-tone", "-o", tmp_path / "r.pfm", "--size", "96x64", "--shading", "cpu", "-q",
        "--gbuffer-out", tmp_path / "g.exr")
    assert np.array_equal(np.asarray(image)[..., :3], read_pfm(tmp_path / "r.pfm"))
    gb = result.gbuffer
    assert isinstance(gb, ps.GBuffer) and (gb.width, gb.height) == (96, 64)
    assert gb.projection == "perspective" and gb.world_to_camera is not None
    file_gb = ps.read_gbuffer(tmp_path / "g.exr")
    assert np.array_equal(gb.normal, file_gb.normal) and np.array_equal(gb.curvature, file_gb.curvature)
    # render -> shade reproduces the render's pixels (SPEC §4b), and the AOVs.
    again = ps.shade(gb, "builtin:two-tone", aovs=True)
    assert np.array_equal(np.asarray(again.image), np.asarray(image))
    for a, b in zip(again.u, result.u):
        assert np.array_equal(a, b)
    style = ps.Style.preset("two-tone")
    assert result.layers == [i for i, layer in enumerate(style.layers) if layer.enabled]
    assert set(result.timings) >= {"gbuffer_ms", "shade_ms"}


def test_render_gl_backend_agrees_with_cpu(scene):
    cpu = ps.render(scene, "builtin:sunset", size=(64, 48), shading="cpu", encoding="display")
    gl = ps.render(scene, "builtin:sunset", size=(64, 48), shading="gl", encoding="display")
    diff = np.abs(np.asarray(cpu) - np.asarray(gl))
    assert np.mean(diff.max(axis=2) > 5 / 255) < 0.01  # the GL parity tests' kind of bound


def test_camera_samples_and_time(scene):
    style = ps.Style.preset("comic")
    a = ps.render(scene, style, size=(48, 32), camera=(0, 0))
    b = ps.render(scene, style, size=(48, 32), camera=(90, 10, 3.0))
    assert not np.array_equal(np.asarray(a), np.asarray(b))
    ss = ps.render(scene, style, size=(48, 32), samples=4)
    assert ss.shape == (32, 48, 4)
    style.layers[0].cutoff = ps.Curve("time", [(0, 20), (1, 120)])
    t0 = ps.render(scene, style, size=(48, 32), time=0)
    t1 = ps.render(scene, style, size=(48, 32), time=1)
    assert not np.array_equal(np.asarray(t0), np.asarray(t1))
    world = ps.Style.preset("comic")
    for layer in world.layers:
        layer.light.space = "world"
    turned = ps.render(scene, world, size=(48, 32), light_turn=90)
    assert not np.array_equal(np.asarray(turned), np.asarray(ps.render(scene, world, size=(48, 32))))
    full = ps.render(scene, world, size=(48, 32), light_turn=360)
    np.testing.assert_allclose(np.asarray(full), np.asarray(ps.render(scene, world, size=(48, 32))), atol=1e-5)
    with pytest.raises(ps.Error, match="samples"):
        ps.render(scene, style, size=(48, 32), samples=3)
    with pytest.raises(ValueError, match="elevation"):
        ps.render(scene, style, size=(48, 32), camera=(0, 95))
    with pytest.raises(ValueError, match="size"):
        ps.render(scene, style, size=(0, 32))


def test_mesh_from_arrays():
    # An octahedron: prepared (normals, tangents, curvature) like an imported mesh.
    positions = np.array([[1, 0, 0], [-1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1], [0, 0, -1]], dtype=np.float32)
    triangles = np.array([[0, 2, 4], [2, 1, 4], [1, 3, 4], [3, 0, 4], [2, 0, 5], [1, 2, 5], [3, 1, 5], [0, 3, 5]])
    mesh = ps.Mesh(positions, triangles)
    assert mesh.triangle_count == 8 and mesh.normals.shape == (mesh.vertex_count, 3)
    assert np.all(mesh.curvature > 0)  # convex everywhere
    image = ps.render((positions, triangles), "builtin:default", size=(40, 40))
    assert np.asarray(image)[20, 20, 3] == 1  # the centre is covered
    with pytest.raises(ps.Error, match="index 9"):
        ps.Mesh(positions, np.array([[0, 1, 9]]))
    with pytest.raises(ps.Error, match="unsupported|extension"):
        ps.load_mesh("model.xyz")


def test_contact_sheet_tiles_the_renders(scene):
    names = ["builtin:comic", "builtin:sunset", "builtin:wrapped"]
    sheet = ps.contact_sheet(names, scene, size=(32, 24), columns=2)
    assert sheet.shape == (48, 64, 4) and sheet.encoding == "linear"
    assert sheet.labels == [ps.Style.load(n).name for n in names]
    second = ps.render(scene, names[1], size=(32, 24))
    assert np.array_equal(np.asarray(sheet[0:24, 32:64]), np.asarray(second.to_linear()))
    assert np.all(np.asarray(sheet[24:48, 32:64]) == 0)  # the empty cell
    assert sheet._repr_png_()[:4] == b"\x89PNG"


def test_mesh_files_import_like_the_cli(tmp_path, cli):
    from conftest import read_pfm

    spider = "/usr/share/assimp/models/OBJ/spider.obj"  # assimp-testmodels (scripts/install-deps.sh)
    mesh = ps.load_mesh(spider)
    assert mesh.triangle_count > 1000 and mesh.tangents.shape == (mesh.vertex_count, 3)
    image = ps.render(mesh, "builtin:sunset", size=(64, 48), shading="cpu")
    cli("render", spider, "-s", "builtin:sunset", "-o", tmp_path / "s.pfm", "--size", "64x48", "--shading", "cpu", "-q")
    assert np.array_equal(np.asarray(image)[..., :3], read_pfm(tmp_path / "s.pfm"))
    with pytest.raises(ps.Error, match="more than the limit"):
        ps.load_mesh("/usr/share/assimp/models/invalid/OutOfMemory.off")
