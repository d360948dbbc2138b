"""Styles as Python objects: the C++ parser's checks and messages, round trips, views."""
import json
import pathlib

import pytest

import primshade as ps


DATA = pathlib.Path(__file__).resolve().parent / "data"


def comic():
    """A fixed copy of an early comic preset (the presets themselves may change)."""
    return ps.Style.load(DATA / "comic.json")


def test_presets_load_and_round_trip(tmp_path):
    assert {"comic", "default", "sunset", "wrapped"} <= set(ps.presets())
    assert ps.Style.preset("comic") == ps.Style.load("builtin:comic")
    for name in ps.presets():
        style = ps.Style.preset(name)
        assert ps.Style.from_dict(style.to_dict()) == style
        assert ps.Style.from_json(style.to_json()) == style
        path = tmp_path / f"{name}.json"
        style.save(path)
        assert ps.Style.load(path) == style
        assert path.read_text() == style.to_json()


def test_to_dict_is_the_canonical_file_with_every_key():
    d = comic().to_dict()
    assert d["primshade_style"] == 1
    assert d["background"] == "#fdf6e3"
    layer = d["layers"][1]
    assert layer["name"] == "highlight"
    assert layer["specularity"] == 1 and layer["cutoff"] == 14
    # Defaults written out, as serializeStyle does.
    assert layer["anisotropy"] == 0 and layer["transition"] == 1 and layer["blend"] == "over"
    assert layer["ramp"]["domain"] == "cutoff" and layer["ramp"]["slope"] == 1


def test_attribute_access_reads_and_writes_through_views():
    style = comic()
    layer = style.layers[0]
    assert layer.name == "cel" and layer.cutoff == 90
    style.layers[0].cutoff = 75
    assert style.layers[0].cutoff == 75 and layer.cutoff == 75
    assert style.to_dict()["layers"][0]["cutoff"] == 75
    layer.light.space = "world"
    assert style.layers[0].light.space == "world"
    assert style.layers[0].light.direction == (0.4, 0.6, 0.7)
    style.layers[0].ramp.stops[1].color = (1, 0, 0)
    assert style.layers[0].ramp.stops[1].color == "#ff0000"
    assert style.layers.by_name("highlight").cutoff == 14


def test_bad_value_raises_the_files_error_with_its_json_path(tmp_path):
    style = comic()
    with pytest.raises(ps.StyleError) as info:
        style.layers[0].cutoff = 200
    assert info.value.errors == ["layers[0].cutoff: 200 is outside [0.01, 180]"]
    assert isinstance(info.value, ps.Error)
    assert style.layers[0].cutoff == 90  # unchanged
    # The same message a file gives.
    d = comic().to_dict()
    d["layers"][0]["cutoff"] = 200
    path = tmp_path / "bad.json"
    path.write_text(json.dumps(d))
    with pytest.raises(ps.StyleError) as from_file:
        ps.Style.load(path)
    assert from_file.value.errors == info.value.errors
    assert from_file.value.file == str(path)
    assert str(from_file.value) == f"{path}: layers[0].cutoff: 200 is outside [0.01, 180]"


def test_unknown_keys_enums_and_types_are_reported_like_files():
    style = comic()
    with pytest.raises(ps.StyleError) as info:
        style.layers[0].light.colr = "#ffffff"
    assert info.value.errors == ['layers[0].light: unknown key "colr" (did you mean "color"?)']
    with pytest.raises(ps.StyleError) as info:
        style.layers[1].blend = "overlay"
    assert info.value.errors[0].startswith('layers[1].blend: "overlay" is not one of over, add, multiply')
    with pytest.raises(ps.StyleError) as info:
        style.layers[0].enabled = 1
    assert info.value.errors == ["layers[0].enabled: expected a boolean (true or false), got a number"]
    with pytest.raises(ps.StyleError) as info:
        style.base = "#12345g"
    assert 'base: "#12345g" is not a colour' in info.value.errors[0]
    with pytest.raises(ps.StyleError) as info:
        style.layers[0].cutoff = float("nan")
    assert info.value.errors[0].startswith("layers[0].cutoff: nan is not a finite number")
    assert style == comic()


def test_light_forms():
    style = comic()
    light = style.layers[0].light
    with pytest.raises(ps.StyleError) as info:
        light.azimuth = 30
    assert "give either \"direction\" or \"azimuth\" and \"elevation\", not both" in str(info.value)
    light.update(direction=None, azimuth=30, elevation=45)
    assert light.direction is None and light.azimuth == 30 and light.elevation == 45
    assert light.anchor is None
    light.anchor = {"point": (0, 1, 0)}
    assert light.anchor.point == (0, 1, 0)
    del light.anchor
    assert light.anchor is None


def test_curves():
    style = comic()
    layer = style.layers[0]
    layer.cutoff = ps.Curve("time", [(0, 30), (2, 90)], interpolation="smooth")
    c = layer.cutoff
    assert isinstance(c, ps.Curve)
    assert c.driver == "time" and c.keys == ((0, 30), (2, 90)) and c.interpolation == "smooth"
    c.keys = [(0, 45), (1, 60), (3, 120)]
    assert layer.cutoff.keys[2] == (3, 120)
    with pytest.raises(ps.StyleError) as info:
        layer.cutoff = ps.Curve("time", [(0, 30), (2, 500)])
    assert info.value.errors == ["layers[0].cutoff.keys[1][1]: 500 is outside [0.01, 180]"]
    with pytest.raises(ps.StyleError) as info:
        ps.Curve("time", [(1, 30), (0, 40)])
    assert info.value.errors[0].startswith("keys[1][0]: 0 is not greater than the previous key's x (1)")
    with pytest.raises(ps.StyleError) as info:
        ps.Curve("tmie", [(0, 1)])
    assert info.value.errors[0].startswith('driver: "tmie" is not one of')
    # light_facing is fine on a layer parameter (only a light's own angles refuse it).
    layer.opacity = ps.Curve("light_facing", [(-1, 0), (1, 1)])
    assert layer.opacity.driver == "light_facing"
    with pytest.raises(ps.StyleError) as info:
        layer.light.update(direction=None, azimuth=ps.Curve("light_facing", [(0, 1)]), elevation=0)
    assert "cannot drive a light's own azimuth or elevation" in str(info.value)
    layer.cutoff = 80
    assert layer.cutoff == 80


def test_every_layer_param_key_of_core_reads_as_a_curve():
    # The keys come from core's description of a layer (layer_schema.hpp), not a Python copy.
    from primshade import _primshade
    keys = _primshade.layer_param_keys
    assert set(keys) == {"opacity", "tint", "specularity", "extent", "cutoff", "falloff", "anisotropy",
                         "enhancement", "transition"}
    style = comic()
    layer = style.layers[0]
    for key in keys:
        setattr(layer, key, ps.Curve("time", [(0, 0.25), (1, 0.5)]))
        assert isinstance(getattr(layer, key), ps.Curve), key
        assert getattr(layer, key).keys == ((0, 0.25), (1, 0.5)), key


def test_ramps_and_keyed_ramps():
    style = comic()
    layer = style.layers[0]
    layer.ramp = ps.Ramp([(0, "#000000"), ps.Stop(0.5, "#ffffff", alpha=0.5)], interpolation="constant")
    assert len(layer.ramp.stops) == 2 and layer.ramp.stops[1].alpha == 0.5
    layer.ramp.stops.append(ps.Stop(0.9, "#ff0000"))
    assert [s.pos for s in layer.ramp.stops] == [0, 0.5, 0.9]
    with pytest.raises(ps.StyleError) as info:
        layer.ramp.stops[1].pos = 0.95
    assert info.value.errors == [
        "layers[0].ramp.stops[2].pos: 0.9 is less than the previous stop's pos (0.95); stop positions must not decrease"]
    two = ps.Ramp([(0, "#000000"), (1, "#ffffff")])
    layer.ramp = ps.RampCurve("time", [(0, two), (1, ps.Ramp([(0, "#ff0000"), (1, "#00ff00")]))])
    keyed = layer.ramp
    assert isinstance(keyed, ps.RampCurve) and keyed.driver == "time"
    assert keyed.keys[1][1].stops[0].color == "#ff0000"
    keyed.keys[1][1].stops[0].color = "#0000ff"
    assert style.layers[0].ramp.keys[1][1].stops[0].color == "#0000ff"
    message = "keys[1][1].stops: key 1 has 1 stops, the first key has 2 (every key ramp needs the same stop count)"
    with pytest.raises(ps.StyleError) as info:
        ps.RampCurve("time", [(0, two), (1, ps.Ramp([(0, "#ff0000")]))])
    assert info.value.errors == [message]
    with pytest.raises(ps.StyleError) as info:
        layer.ramp = {"driver": "time", "keys": [[0, two], [1, {"stops": [{"pos": 0, "color": "#ff0000"}]}]]}
    assert info.value.errors == ["layers[0].ramp." + message]


def test_detached_objects_are_checked_with_relative_paths():
    with pytest.raises(ps.StyleError) as info:
        ps.Layer(cutoff=200)
    assert info.value.errors == ["cutoff: 200 is outside [0.01, 180]"]
    with pytest.raises(ps.StyleError) as info:
        ps.Stop(1.5, "#ffffff")
    assert info.value.errors == ["pos: 1.5 is outside [0, 1]"]
    with pytest.raises(ps.StyleError) as info:
        ps.Light(direction=(0, 0, 0))
    assert info.value.errors[0].startswith("direction")
    layer = ps.Layer(light=ps.Light(direction=(0, 0, 1), space="view"), cutoff=75, falloff=75, name="key")
    layer.specularity = 0.5
    assert layer.to_dict()["specularity"] == 0.5 and layer.to_dict()["extent"] == 0


def test_layer_list_edits_and_limits():
    style = ps.Style(name="mine", base="#101010", layers=[ps.Layer(name="a")])
    assert style.name == "mine" and len(style.layers) == 1
    style.layers.append(ps.Layer(name="b", blend="add"))
    style.layers.insert(0, {"name": "c", "light": {"direction": [1, 0, 0]}})
    assert [l.name for l in style.layers] == ["c", "a", "b"]
    style.layers.move(0, 2)
    assert [l.name for l in style.layers] == ["a", "b", "c"]
    removed = style.layers.pop(1)
    assert removed["name"] == "b" and [l.name for l in style.layers] == ["a", "c"]
    del style.layers[0]
    assert [l.name for l in style.layers] == ["c"]
    style.layers.append(comic().layers[2])  # a view of another style is copied
    assert style.layers[1].name == "contour"
    with pytest.raises(ps.StyleError) as info:
        style.layers.extend([ps.Layer()] * 63)
    assert len(style.layers) == 2
    assert "layers" in str(info.value) and "64" in str(info.value)
    with pytest.raises(IndexError):
        style.layers[5]


def test_style_errors_from_dict_list_every_problem():
    d = comic().to_dict()
    d["layers"][0]["cutoff"] = 500
    d["layers"][2]["falloff"] = -1
    with pytest.raises(ps.StyleError) as info:
        ps.Style.from_dict(d)
    assert info.value.errors == ["layers[0].cutoff: 500 is outside [0.01, 180]",
                                 "layers[2].falloff: -1 is outside [0, 180]"]
    with pytest.raises(ps.StyleError) as info:
        ps.Style.from_dict({"primshade_style": 2, "layers": []})
    assert "written by a newer primshade" in str(info.value)
    with pytest.raises(ps.StyleError):
        ps.Style.from_json('{"primshade_style": 1, "layers": [], "layers": []}')
    with pytest.raises(ps.Error):
        ps.Style.load("builtin:nope")


def test_copies_and_pickles_are_independent_styles():
    import copy
    import pickle

    style = comic()
    for other in (style.copy(), copy.copy(style), copy.deepcopy(style), pickle.loads(pickle.dumps(style))):
        assert other == style
        other.layers[0].cutoff = 45
        assert style.layers[0].cutoff == 90
