"""The checks of what the explorer's page sets: every key, every kind of wrong value."""

from __future__ import annotations

import math

import pytest

from lightmodel.options import BACKENDS, COLOR_SPACES, SHADINGS, SPECULAR_MODELS
from lightmodel.tools.explore.controls import RULES, Accepted, check_value

#: Values no control sends, whatever the key: wrong types, NaN, infinities, huge and odd values.
HOSTILE = [None, True, False, math.nan, math.inf, -math.inf, 1e308, -1e308, "", "0.5", [0.5], {"x": 1},
           "#12345g", "javascript:alert(1)", "a" * 10_000]

#: Good values, one or more per key (the ends of each control's range included).
GOOD = {
    "ka": [0, 0.0, 1, 0.37], "kd": [1.0], "ks": [0.5], "ka_color": ["#000000", "#FFaa00"], "kd_color": ["#ffffff"],
    "ks_color": ["#123456"], "shininess_zero": [True, False], "shininess_log": [-1, 6, 2.5],
    "specular_model": list(SPECULAR_MODELS), "shading": list(SHADINGS), "backend": list(BACKENDS), "color_space": list(COLOR_SPACES),
    "tolerance": [0.1, 10], "l_type": ["point", "directional", "spot", "ambient", "hemisphere"], "l_frame": ["world", "camera"],
    **{f"l_{k}": [-1e6, 0, 3.5, 1e6] for k in ("px", "py", "pz", "dx", "dy", "dz", "ux", "uy", "uz")},
    "l_La": ["#010203"], "l_Ld": ["#ffffff"], "l_Ls": ["#000000"], "l_sky": ["#87CEFA"], "l_ground": ["#332211"], "l_intensity": [0, 3],
    "l_temperature": [0, 1667, 6500, 25000], "l_cone_angle": [1, 89],
}


def test_every_rule_has_good_values():
    assert set(GOOD) == set(RULES)


@pytest.mark.parametrize("key", sorted(RULES))
def test_good_values_pass(key):
    for value in GOOD[key]:
        got = check_value(key, value)
        assert got == (value.lower() if isinstance(value, str) and value.startswith("#") else value)
        assert type(got) is (float if isinstance(value, (int, float)) and not isinstance(value, bool)
                             else type(value))


@pytest.mark.parametrize("key", sorted(RULES))
def test_hostile_values_fail_naming_the_key(key):
    for value in HOSTILE:
        if key == "shininess_zero" and isinstance(value, bool):
            continue
        with pytest.raises(ValueError) as exc:
            check_value(key, value)
        message = str(exc.value)
        assert message.startswith(f"{key} must be ") and len(message) < 200, message


@pytest.mark.parametrize("key, value", [
    ("ka", -0.01), ("kd", 1.01), ("shininess_log", 6.5), ("tolerance", 0.0), ("l_intensity", 3.5),
    ("l_temperature", 1000), ("l_temperature", 30000), ("l_cone_angle", 90), ("l_px", 1.5e6),
    ("shading", "PHONG"), ("backend", "opengl"), ("l_type", "area"), ("specular_model", "Blinn"), ("l_uz", -1.5e6),
    ("l_sky", "skyblue"), ("l_ground", "#3322"), ("l_type", "Hemisphere"),
    ("specular_model", "cook-torrance"),
])
def test_out_of_range(key, value):
    with pytest.raises(ValueError, match=f"^{key} must be"):
        check_value(key, value)


def test_keys_the_page_may_not_set():
    for key in ("save_path", "save_target", "lights", "readout_error", "trame__title"):
        with pytest.raises(ValueError, match="cannot be set by the page"):
            check_value(key, "x")


def test_accepted_keeps_the_last_good_values():
    a = Accepted({"kd": 1.5, "l_px": 2.0e7})  # from a scene file, beyond the controls' ranges
    assert a.take({"kd": 1.5, "l_px": 2.0e7}) == ({"kd": 1.5, "l_px": 2.0e7}, [], False)  # kept as given
    values, errors, changed = a.take({"kd": 0.5, "l_px": "far"})
    assert values == {"kd": 0.5, "l_px": 2.0e7} and changed and errors == ["l_px must be a number from -1e+06 "
                                                                               "to 1e+06, got 'far'"]
    assert a.take({"kd": 1.5, "l_px": 2.0e7})[1] == ["kd must be from 0 to 1, got 1.5"]  # once changed, checked
    assert a.take({"kd": 1, "l_px": 2.0e7}) == ({"kd": 1.0, "l_px": 2.0e7}, [], True)
    assert a.take({"kd": True, "l_px": 2.0e7})[1] == ["kd must be a number from 0 to 1, got True"]  # not 1
