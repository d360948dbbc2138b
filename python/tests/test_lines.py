"""Ink lines (SPEC §6b) through Python: the style's "lines" key is carried, checked by the
C++ parser, and drawn by ``render``."""
import numpy as np
import pytest

import primshade as ps


def test_lines_key_round_trips_and_render_draws_it():
    ink = ps.Style.preset("ink")
    d = ink.to_dict()
    assert [s["name"] for s in d["lines"]] == ["outline", "creases"]
    assert ps.Style.from_dict(d) == ink
    plain = {k: v for k, v in d.items() if k != "lines"}
    scene = ps.default_scene()
    drawn = np.asarray(ps.render(scene, ink, size=(96, 64), shading="cpu", encoding="display"))
    bare = np.asarray(ps.render(scene, ps.Style.from_dict(plain), size=(96, 64), shading="cpu", encoding="display"))
    darker = (bare[..., :3] - drawn[..., :3]).max(axis=-1)
    assert (darker > 0.3).sum() > 50  # the ink lines
    assert (darker > 0.3).sum() < drawn.shape[0] * drawn.shape[1] // 4


def test_a_malformed_line_set_is_a_style_error():
    with pytest.raises(ps.StyleError, match=r"lines\[0\]\.width: -1 is outside \[0, 1000\]"):
        ps.Style.from_dict({"primshade_style": 1, "layers": [], "lines": [{"width": -1}]})


def test_shade_of_a_gbuffer_draws_image_space_lines():
    # As `primshade shade`: silhouettes from the G-buffer's coverage and depth (no mesh).
    g = ps.analytic_gbuffer(96, 64)
    outline = {"primshade_style": 1, "base": "#ffffff", "background": "#ffffff", "layers": [],
               "lines": [{"kinds": ["silhouette"], "width": 3, "color": "#000000"}]}
    plain = {k: v for k, v in outline.items() if k != "lines"}
    drawn = np.asarray(ps.shade(g, ps.Style.from_dict(outline), encoding="display"))
    bare = np.asarray(ps.shade(g, ps.Style.from_dict(plain), encoding="display"))
    darker = (bare[..., :3] - drawn[..., :3]).max(axis=-1)
    assert (darker > 0.5).sum() > 100  # the shapes' outlines
    assert (darker > 0.5).sum() < drawn.shape[0] * drawn.shape[1] // 3
