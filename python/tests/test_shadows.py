"""SPEC §3b from Python: a light's ``shadows``, the G-buffer's shadow planes (S<i>) and
shading with them."""
import numpy as np
import pytest

import primshade as ps


def flat_gbuffer(width=8, height=4):
    normal = np.zeros((height, width, 3), np.float32)
    normal[..., 2] = 1
    return ps.GBuffer(normal)


def casting_style():
    return ps.Style(background="#000000", layers=[
        ps.Layer(light=ps.Light(direction=(0, 0, 1), space="view", shadows={"softness": 0, "strength": 1}),
                 cutoff=90, falloff=90, ramp=ps.Ramp([ps.Stop(0, "#ffffff")]))])


def test_light_carries_shadows():
    style = casting_style()
    assert style.layers[0].light.shadows.softness == 0
    assert style.layers[0].light.shadows.strength == 1
    assert ps.Style.from_json(style.to_json()).layers[0].light.shadows.strength == 1
    assert ps.Layer().light.shadows is None


def test_gbuffer_shadow_planes_round_trip_and_shade(tmp_path):
    gb = flat_gbuffer()
    assert gb.shadows == {}
    s = np.zeros((4, 8), np.float32)
    s[:, :4] = 1  # the left half in shadow
    gb.shadows = {0: s}
    assert list(gb.shadows) == [0] and np.array_equal(gb.shadows[0], s)
    gb.write_exr(tmp_path / "g.exr")
    back = ps.read_gbuffer(tmp_path / "g.exr")
    assert np.array_equal(back.shadows[0], s)
    image = ps.shade(gb, casting_style(), encoding="blend")
    assert np.allclose(image[:, :4, :3], 0) and np.allclose(image[:, 4:, :3], 1)
    with pytest.raises(ps.Error, match="outside \\[0, 1\\]"):
        gb.shadows = {0: np.full((4, 8), 2, np.float32)}
    assert np.array_equal(gb.shadows[0], s)  # a rejected plane leaves it unchanged
    gb.shadows = None
    assert gb.shadows == {}
