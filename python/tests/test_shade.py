"""primshade.shade on numpy G-buffers: known answers, the CLI's pixels, AOVs, threads, errors."""
import threading
import time as clock

import numpy as np
import pytest

import primshade as ps
from conftest import read_pfm, sphere_gbuffer

LIGHT = np.array([0.3, 0.5, 0.8]) / np.linalg.norm([0.3, 0.5, 0.8])


def lambert_style(background="transparent"):
    return ps.Style(base="#000000", background=background, layers=[
        ps.Layer(light=ps.Light(direction=tuple(LIGHT), space="view"), cutoff=90, falloff=60)])


def test_lambert_special_case_on_a_numpy_sphere():
    normal, inside = sphere_gbuffer(48)
    result = ps.shade({"normal": normal}, lambert_style(), encoding="blend", smooth=False, aovs=True)
    image = result.image
    assert isinstance(image, ps.Image) and image.shape == (48, 48, 4) and image.dtype == np.float32
    assert image.encoding == "blend" and image.transparent
    expected = np.maximum(normal.astype(np.float64) @ LIGHT, 0)
    assert np.max(np.abs(image[..., 0][inside] - expected[inside])) < 1e-3
    assert np.array_equal(image[..., 3], inside.astype(np.float32))
    assert np.all(image[~inside] == 0)
    # AOVs: u = acos(n.l) and I(u) = max(n.l, 0) where shaded; pi and 0 elsewhere.
    u, intensity = result.aov(0)
    assert u.shape == (48, 48) and intensity.dtype == np.float32
    cos = np.clip(normal.astype(np.float64) @ LIGHT, -1, 1)
    assert np.max(np.abs(u[inside] - np.arccos(cos[inside]))) < 1e-3
    assert np.max(np.abs(intensity[inside] - expected[inside])) < 1e-3
    assert np.all(u[~inside] == np.float32(np.pi)) and np.all(intensity[~inside] == 0)


def test_linear_encoding_is_srgb_decoded_and_premultiplied():
    normal, inside = sphere_gbuffer(32)
    gb = ps.GBuffer(normal)
    blend = ps.shade(gb, lambert_style(), encoding="blend")
    linear = ps.shade(gb, lambert_style())
    display = ps.shade(gb, lambert_style(), encoding="display")
    assert linear.encoding == "linear"
    a = blend[..., 3:4]
    np.testing.assert_allclose(linear[..., :3], ps.srgb_to_linear(blend[..., :3]) * a, atol=1e-6)
    np.testing.assert_allclose(display, blend, atol=1e-6)  # sRGB blend space: display = blend values
    np.testing.assert_allclose(linear.to_display(), display, atol=2e-5)
    # Opaque background: alpha 1, colour over the background.
    opaque = ps.shade(gb, lambert_style("#336699"), encoding="display")
    assert np.all(opaque[..., 3] == 1)
    np.testing.assert_allclose(opaque[0, 0, :3], [0x33 / 255, 0x66 / 255, 0x99 / 255], atol=1e-6)


def test_same_pixels_as_the_cli(tmp_path, cli):
    gb = ps.analytic_gbuffer(96, 64)
    gb.write_exr(tmp_path / "g.exr")
    cli("shade", tmp_path / "g.exr", "-s", "builtin:comic", "-o", tmp_path / "cli.pfm", "-q",
        "--aov-dir", tmp_path / "aov")
    result = ps.shade(tmp_path / "g.exr", "builtin:comic", aovs=True)
    mine = np.asarray(result.image)
    assert np.array_equal(mine[..., :3], read_pfm(tmp_path / "cli.pfm"))
    for i, layer in enumerate(result.layers):
        assert np.array_equal(result.u[i], read_pfm(tmp_path / "aov" / f"layer{layer}.u.pfm")[..., 0])
        assert np.array_equal(result.intensity[i], read_pfm(tmp_path / "aov" / f"layer{layer}.I.pfm")[..., 0])
    # The G-buffer read back from the file and the in-memory one shade alike (comic's ink
    # lines thin with depth: the file's depth range is a float header attribute, the
    # in-memory one a double, so their widths may differ in the 7th digit).
    np.testing.assert_allclose(np.asarray(ps.shade(gb, "builtin:comic")), mine, rtol=0, atol=1e-6)
    # Without smoothing, as `primshade shade --no-smooth`.
    cli("shade", tmp_path / "g.exr", "-s", "builtin:comic", "-o", tmp_path / "hard.pfm", "-q", "--no-smooth")
    hard = ps.shade(gb, "builtin:comic", smooth=False)
    np.testing.assert_allclose(np.asarray(hard)[..., :3], read_pfm(tmp_path / "hard.pfm"), rtol=0, atol=1e-6)


def test_gbuffer_from_arrays_round_trips_and_matches_the_dict_form(tmp_path):
    src = ps.analytic_gbuffer(40, 30)
    arrays = {k: getattr(src, k) for k in ("normal", "position", "tangent", "curvature", "coverage")}
    assert arrays["normal"].shape == (30, 40, 3) and arrays["curvature"].shape == (30, 40)
    gb = ps.GBuffer(**arrays, world_to_camera=src.world_to_camera)
    for k, v in arrays.items():
        assert np.array_equal(getattr(gb, k), v)
    np.testing.assert_array_equal(gb.world_to_camera, np.eye(4))
    style = ps.Style.preset("sunset")
    a = ps.shade(arrays, style)
    assert np.array_equal(np.asarray(a), np.asarray(ps.shade(src, style)))
    # Non-contiguous float64 input is converted.
    b = ps.shade({k: np.asfortranarray(v.astype(np.float64)) for k, v in arrays.items()}, style)
    assert np.array_equal(np.asarray(a), np.asarray(b))
    gb.write_pfm(tmp_path / "pfm")
    back = ps.read_gbuffer(tmp_path / "pfm")
    assert np.array_equal(back.normal, gb.normal) and back.tangent is not None
    gb.tangent = None
    assert gb.tangent is None


def test_threads_give_identical_pixels_and_time_drives_curves():
    gb = ps.analytic_gbuffer(64, 48)
    style = ps.Style.preset("comic")
    one = ps.shade(gb, style, threads=1)
    assert np.array_equal(np.asarray(one), np.asarray(ps.shade(gb, style, threads=0)))
    style.layers[0].cutoff = ps.Curve("time", [(0, 30), (1, 120)])
    at0 = ps.shade(gb, style, time=0)
    at1 = ps.shade(gb, style, time=1)
    style.layers[0].cutoff = 120
    assert np.array_equal(np.asarray(at1), np.asarray(ps.shade(gb, style)))
    assert not np.array_equal(np.asarray(at0), np.asarray(at1))


def test_shade_releases_the_gil():
    gb = ps.analytic_gbuffer(640, 480)
    style = ps.Style.preset("comic")
    done = threading.Event()
    count = 0

    def work():
        for _ in range(5):
            ps.shade(gb, style, threads=1)
        done.set()

    t = threading.Thread(target=work)
    start = clock.perf_counter()
    t.start()
    while not done.is_set():
        count += 1
        clock.sleep(0)
    t.join()
    elapsed = clock.perf_counter() - start
    # Held GIL: this loop would run only between calls (a handful of iterations).
    assert count > 100, (count, elapsed)


def test_bad_gbuffers_raise_one_clear_error():
    normal, _ = sphere_gbuffer(16)
    with pytest.raises(ValueError, match=r"normal: expected an array of shape \(H, W, 3\), got \(16, 16\)"):
        ps.GBuffer(normal[..., 0])
    with pytest.raises(ValueError, match=r"curvature: expected shape \(16, 16\), got \(8, 16\)"):
        ps.GBuffer(normal, curvature=np.zeros((8, 16)))
    bad = normal.copy()
    bad[8, 8] = np.nan
    with pytest.raises(ps.Error, match=r"pixel \(8, 8\): normal N = \(nan, nan, nan\) is not finite"):
        ps.GBuffer(bad, coverage=np.ones((16, 16)))
    gb = ps.GBuffer(normal)
    with pytest.raises(ps.Error, match=r"coverage A = 2 is outside \[0, 1\]"):
        gb.coverage = np.full((16, 16), 2.0)
    assert gb.coverage is None  # unchanged
    gb.projection = "perspective"
    with pytest.raises(ps.Error, match="perspective"):
        ps.shade(gb, lambert_style())
    with pytest.raises(ps.Error, match="no such file"):
        ps.shade("/nonexistent/g.exr", lambert_style())
    with pytest.raises(ValueError, match="unknown key"):
        ps.shade({"normal": normal, "normals": normal}, lambert_style())
    with pytest.raises(ValueError, match="time"):
        ps.shade({"normal": normal}, lambert_style(), time=float("inf"))
    with pytest.raises(ValueError, match="encoding"):
        ps.shade({"normal": normal}, lambert_style(), encoding="srgb")


def test_images_show_and_save_themselves(tmp_path, cli):
    gb = ps.analytic_gbuffer(32, 24)
    image = ps.shade(gb, "builtin:comic")
    png = image._repr_png_()
    assert png[:8] == b"\x89PNG\r\n\x1a\n"
    assert int.from_bytes(png[16:20], "big") == 32 and int.from_bytes(png[20:24], "big") == 24
    image.save(tmp_path / "a.pfm")
    assert np.array_equal(read_pfm(tmp_path / "a.pfm"), np.asarray(image)[..., :3])
    image.save(tmp_path / "a.png")
    assert (tmp_path / "a.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    image.save(tmp_path / "a.jpg")
    assert (tmp_path / "a.jpg").read_bytes()[:3] == b"\xff\xd8\xff"
    with pytest.raises(ps.Error, match="unknown image extension"):
        image.save(tmp_path / "a.tif")
    assert not (tmp_path / "a.tif").exists()


def test_outputs_are_the_engines_buffers_without_a_copy():
    gb = ps.analytic_gbuffer(32, 16)
    result = ps.shade(gb, "builtin:comic", encoding="blend", aovs=True)
    raw = np.asarray(result.image)
    assert not raw.flags.owndata and raw.base is not None  # a view of the C++ ImageF
    assert raw.flags.c_contiguous and raw.flags.writeable
    assert all(not u.flags.owndata for u in result.u)
    t = result.timings
    assert set(t) == {"frame_ms", "shade_ms", "encode_ms"} and all(v >= 0 for v in t.values())
    assert result.image.timings == t


def test_a_gbuffer_changed_while_another_thread_shades_it():
    gb = ps.analytic_gbuffer(320, 240)
    style = ps.Style.preset("comic")
    curvature = gb.curvature
    errors = []

    def work():
        try:
            for _ in range(10):
                ps.shade(gb, style, threads=1)
        except Exception as e:  # noqa: BLE001 - reported below
            errors.append(e)

    threads = [threading.Thread(target=work) for _ in range(2)]
    for t in threads:
        t.start()
    for i in range(20):
        gb.curvature = None if i % 2 else curvature  # waits for the shades reading it
    for t in threads:
        t.join()
    assert not errors
    gb.curvature = curvature
    assert np.array_equal(np.asarray(ps.shade(gb, style)), np.asarray(ps.shade(ps.analytic_gbuffer(320, 240), style)))
