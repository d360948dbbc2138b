"""SPEC §4c from Python: the G-buffer's albedo, material indices and names, "base":
"material", tints and per-material styles (``materials=``)."""
import numpy as np
import pytest

import primshade as ps


def flat_gbuffer(width=8, height=4):
    """Every pixel covered facing the camera; columns < 4 material 0, the rest material 1."""
    normal = np.zeros((height, width, 3), np.float32)
    normal[..., 2] = 1
    albedo = np.zeros((height, width, 3), np.float32)
    albedo[..., 0] = np.linspace(0.1, 0.8, width)[None, :]
    albedo[..., 1] = 0.25
    albedo[..., 2] = 0.5
    material = np.where(np.arange(width)[None, :] < 4, 0, 1).repeat(height, 0).astype(np.float32)
    return ps.GBuffer(normal, albedo=albedo, material=material, materials=["Skin", "Cloth"])


def test_gbuffer_carries_albedo_material_and_names(tmp_path):
    gb = flat_gbuffer()
    assert gb.albedo.shape == (4, 8, 3) and gb.material.shape == (4, 8)
    assert gb.materials == ["Skin", "Cloth"]
    gb.write_exr(tmp_path / "g.exr")
    back = ps.read_gbuffer(tmp_path / "g.exr")
    assert np.array_equal(back.albedo, gb.albedo) and np.array_equal(back.material, gb.material)
    assert back.materials == ["Skin", "Cloth"]
    with pytest.raises(ps.Error, match="material index M = 0.5 is not an integer"):
        gb.material = np.full((4, 8), 0.5, np.float32)
    assert np.array_equal(gb.material, back.material)  # a rejected plane leaves it unchanged
    gb.albedo = None
    assert gb.albedo is None


def test_base_material_and_materials_argument():
    gb = flat_gbuffer()
    style = ps.Style(base="material", blend_space="linear", layers=[])
    image = ps.shade(gb, style, encoding="blend")
    assert np.allclose(image[..., :3], gb.albedo, atol=1e-6)
    # Cloth gets a blue base; Skin keeps the top-level style.
    blue = {"base": "#0000ff", "layers": []}
    image = ps.shade(gb, style, encoding="blend", materials={"Cl*": blue})
    assert np.allclose(image[:, 4:, :3], [0, 0, 1])
    assert np.allclose(image[:, :4, :3], gb.albedo[:, :4], atol=1e-6)
    # A Style works too (its background and blend space are the top level's).
    image2 = ps.shade(gb, style, encoding="blend",
                      materials={"Cloth": ps.Style(base="#0000ff", background="#ff0000", layers=[])})
    assert np.array_equal(image, image2)
    with pytest.raises(TypeError, match="materials"):
        ps.shade(gb, style, materials={"Cloth": 3})


def test_tint_mixes_the_albedo_into_a_layer():
    gb = flat_gbuffer()
    layer = ps.Layer(light=ps.Light(direction=(0, 0, 1)), cutoff=180, falloff=180, tint=1,
                     ramp=ps.Ramp(stops=[ps.Stop(0, "#ffffff")]))
    image = ps.shade(gb, ps.Style(blend_space="linear", layers=[layer]), encoding="blend")
    assert np.allclose(image[..., :3], gb.albedo, atol=1e-6)  # white times a
    layer.tint = 0
    image = ps.shade(gb, ps.Style(blend_space="linear", layers=[layer]), encoding="blend")
    assert np.allclose(image[..., :3], 1.0)


def test_render_of_a_textured_asset_returns_its_albedo_and_materials():
    """render(..., gbuffer=True) of a foreign asset (assimp-testmodels): the Result's G-buffer
    carries the albedo and material planes and names the read-back filled, "base":
    "material" shows the texture, and materials= restyles the asset's material by name."""
    box = "/usr/share/assimp/models/glTF2/BoxTextured-glTF-Binary/BoxTextured.glb"
    flat = ps.Style(base="material", blend_space="linear", layers=[])
    result = ps.render(box, flat, size=(64, 48), gbuffer=True, shading="cpu", encoding="blend")
    gb = result.gbuffer
    assert gb.materials == ["Texture"]
    covered = gb.coverage > 0.999
    assert covered.sum() > 200
    assert gb.albedo is not None and gb.albedo.shape == (48, 64, 3)
    # The texture is orange and white: the albedo varies over the box, in [0, 1].
    albedo = gb.albedo[covered]
    assert albedo.min() >= 0 and albedo.max() <= 1 and albedo.std(axis=0).max() > 0.05
    # With "base": "material" and no layer the picture is the albedo (linear blend space).
    assert np.allclose(np.asarray(result.image)[covered][:, :3], albedo, atol=1e-5)
    # The material by its name: a blue base instead.
    blue = ps.render(box, flat, size=(64, 48), shading="cpu", encoding="blend",
                     materials={"Tex*": {"base": "#0000ff", "layers": []}})
    assert np.allclose(np.asarray(blue)[covered][:, :3], [0, 0, 1])
