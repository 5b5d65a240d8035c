"""VTK's built-in lighting configured as close to a lightmodel material and lights as it allows.

Defines
-------
vtk_equivalent
    The vtkProperty values and VTK lights that reproduce a lightmodel material
    and lights as closely as VTK's built-in lighting can, with notes on what it
    cannot express.
describe_vtk, describe_views
    That configuration, and the exact values of views, as text for the page.
add_vtk_lights
    Put those lights into a plotter.
vtk_relation
    Whether VTK's built-in lighting of a view is configured equivalent to the
    model, or differs (and why).

Examples
--------
>>> import lightmodel as lm
>>> prop, lights, notes = vtk_equivalent(lm.Material(ambient=0.5, shininess=500), [lm.AmbientLight(0.4)])
>>> round(float(prop["ambient_color"][0]), 3), prop["specular_power"], notes
(0.2, 128.0, ['VTK clamps the specular power to 128 (ns = 500)'])
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from ...scene import AmbientLight, DirectionalLight, HemisphereLight, Material, PointLight, as_lights
from .views import View

__all__ = ["vtk_equivalent", "set_vtk_property", "describe_vtk", "describe_views", "add_vtk_lights", "vtk_relation"]


def _grey(c: ArrayLike) -> float | None:
    c = np.asarray(c, dtype=float)
    return float(c[0]) if np.allclose(c, c[0]) else None


def _fmt(v: Any) -> str:
    if isinstance(v, (tuple, list, np.ndarray)):
        vals = [float(x) for x in v]
        if len(set(vals)) == 1:
            return f"{vals[0]:.6g}"
        return "(" + ", ".join(f"{x:.6g}" for x in vals) + ")"
    return f"{float(v):.6g}"


def vtk_equivalent(material: Material, lights: Any, *,
                   scalar_colors: bool = False) -> tuple[dict[str, Any], list[dict[str, Any]], list[str]]:
    """vtkProperty values and VTK lights closest to a lightmodel material and lights.

    VTK adds ``Ambient × AmbientColor`` once and lights each light with one
    colour (its ``DiffuseColor × Intensity``, for diffuse and specular alike).
    So every light's ``La·intensity`` is summed into the property's ambient
    colour (``ka·ΣLa``; a hemisphere light's mean over directions,
    ``intensity·(sky + ground)/2``, noted as not expressed), each light's colour is its ``Ld``, and the specular
    power is ``min(ns, 128)``; VTK's lobe is Phong's (a Blinn material is
    noted as not expressed). With scalar colours shown, VTK replaces the
    property's ambient and diffuse *colours* by the mapped colour, keeping the
    scalar coefficients: ka and kd must then be grey.

    Returns
    -------
    prop : dict
        ``ambient, ambient_color, diffuse, diffuse_color, specular,
        specular_color, specular_power``.
    vtk_lights : list of dict
        ``kind`` ('positional' or 'directional'), ``position``, ``focal_point``,
        ``color`` and ``intensity``.
    notes : list of str
        Where the VTK configuration cannot reproduce the lightmodel one;
        empty when the two are equivalent.
    """
    lights = as_lights(lights)
    notes: list[str] = []
    ka, kd, ks = (np.asarray(c, float) for c in (material.ka, material.kd, material.ks))
    la_sum = np.zeros(3)
    for light in lights:
        la_sum += light.intensity * np.asarray(light.La)
        if isinstance(light, HemisphereLight):  # its mean over all directions, as a constant
            la_sum += light.intensity * (np.asarray(light.sky) + np.asarray(light.ground)) / 2
            if light.sky != light.ground and np.any(ka > 0):
                notes.append("VTK has no hemisphere light: its mean, intensity·(sky + ground)/2, is added "
                             "as a constant ambient colour")
    amb = ka * la_sum
    if np.any(amb > 1):
        notes.append(f"ka·ΣLa = {_fmt(amb)} exceeds 1; vtkProperty clamps colours to [0, 1]")
        amb = np.minimum(amb, 1)
    prop = dict(specular=1.0, specular_color=tuple(ks))
    if scalar_colors:
        ga, gd = _grey(amb), _grey(kd)
        if ga is None or gd is None:
            notes.append("VTK replaces ambient and diffuse colours by the scalar colours: only grey ka·ΣLa and kd carry over")
        prop.update(
            ambient=float(amb.mean()) if ga is None else ga,
            ambient_color=(1.0, 1.0, 1.0),
            diffuse=float(kd.mean()) if gd is None else gd,
            diffuse_color=(1.0, 1.0, 1.0),
        )
    else:
        prop.update(ambient=1.0, ambient_color=tuple(amb), diffuse=1.0, diffuse_color=tuple(kd))
    prop["specular_power"] = min(material.ns, 128.0)
    if material.ns > 128:
        notes.append(f"VTK clamps the specular power to 128 (ns = {material.ns:g})")
    if material.specular_model != "phong" and np.any(ks > 0):
        notes.append(f"VTK's lobe is Phong's, max(R·V, 0)^ns; the {material.specular_model} lobe "
                     "max(N·H, 0)^ns (H = unit(L + V)) is not expressed")
    vtk_lights = []
    for light in lights:
        if isinstance(light, AmbientLight):
            continue
        if light.Ld != light.Ls and np.any(ks > 0):
            notes.append(
                f"VTK lights diffuse and specular with one colour: Ld = {_fmt(light.Ld)} is used, Ls = {_fmt(light.Ls)} is not"
            )
        if isinstance(light, PointLight):
            p = np.asarray(light.position, float)
            vtk_lights.append(
                dict(kind="positional", position=tuple(p), focal_point=tuple(p - (0, 0, 1)), color=light.Ld,
                     intensity=light.intensity)
            )
        elif isinstance(light, DirectionalLight):
            d = np.asarray(light.direction, float)
            vtk_lights.append(
                dict(kind="directional", position=tuple(-d), focal_point=(0.0, 0.0, 0.0), color=light.Ld,
                     intensity=light.intensity)
            )
    return prop, vtk_lights, notes


def set_vtk_property(p: Any, prop: dict[str, Any]) -> None:
    """Set a vtkProperty to the values :func:`vtk_equivalent` gives (coefficients, colours, power)."""
    p.SetAmbient(prop["ambient"])
    p.SetAmbientColor(*prop["ambient_color"])
    p.SetDiffuse(prop["diffuse"])
    p.SetDiffuseColor(*prop["diffuse_color"])
    p.SetSpecular(prop["specular"])
    p.SetSpecularColor(*prop["specular_color"])
    p.SetSpecularPower(prop["specular_power"])


def describe_vtk(prop: dict[str, Any], vtk_lights: Sequence[dict[str, Any]]) -> str:
    """The VTK configuration as text, for the page."""
    lines = [
        "vtkProperty: "
        + ", ".join(f"{k}={_fmt(v)}" for k, v in prop.items() if k != "specular_power")
        + f", specular_power={prop['specular_power']:.6g}"
    ]
    for i, lt in enumerate(vtk_lights):
        where = f"position={_fmt(lt['position'])}" if lt["kind"] == "positional" else (
            f"direction={_fmt(np.subtract(lt['focal_point'], lt['position']))}")
        cone = ", cone_angle=90" if lt["kind"] == "positional" else ""
        lines.append(f"vtkLight {i}: {lt['kind']} scene light, {where}, color={_fmt(lt['color'])}, "
                     f"intensity={lt['intensity']:.6g}{cone}")
    return "\n".join(lines)


def add_vtk_lights(plotter: Any, vtk_lights: Sequence[dict[str, Any]]) -> None:
    import pyvista as pv

    plotter.remove_all_lights()
    for lt in vtk_lights:
        light = pv.Light(
            position=lt["position"], focal_point=lt["focal_point"], color=lt["color"], intensity=lt["intensity"],
            positional=lt["kind"] == "positional", light_type="scene light",
        )
        if lt["kind"] == "positional":
            light.cone_angle = 90.0
            light.attenuation_values = (1.0, 0.0, 0.0)
        plotter.add_light(light)


def describe_views(views: Sequence[View]) -> str:
    """Exact material and light values of views (lightmodel and the VTK equivalent), deduplicated."""
    out: list[str] = []
    seen = set()
    for view in views:
        lights_txt = "lights = [\n" + "".join(f"    {lt!r},\n" for lt in view.lights) + "]"
        if lights_txt not in seen:
            seen.add(lights_txt)
            out.append(lights_txt)
        for s in view.surfaces:
            mat = f"{s.name}: {s.material!r}"
            if not np.allclose(s.matrix, np.eye(4)):
                mat += "\n  model matrix = " + np.array2string(s.matrix, precision=4, suppress_small=True).replace("\n", "\n                 ")
            if s.colors is not None:
                mat += f"\n  per-{s.color_association} colours ({len(s.colors)} of them) multiply ka and kd"
            prop, vl, notes = vtk_equivalent(s.material, view.lights, scalar_colors=s.colors is not None)
            mat += "\n  VTK: " + describe_vtk(prop, vl).replace("\n", "\n       ")
            for n in notes:
                mat += f"\n  VTK cannot match: {n}"
            key = mat + lights_txt
            if key not in seen:
                seen.add(key)
                out.append(mat)
    return "\n".join(out)



def vtk_relation(view: View, shading: str = "phong") -> dict[str, Any]:
    """``equivalent=True`` or ``differs=<why>`` for VTK's built-in lighting of a view against the model."""
    why = []
    for s in view.surfaces:
        for n in vtk_equivalent(s.material, view.lights, scalar_colors=s.colors is not None)[2]:
            if n not in why:
                why.append(n)
    if shading == "gouraud":
        why.insert(0, "VTK's 'Gouraud' lights per fragment like its Phong (there is no per-vertex lighting in "
                      "VTK's OpenGL2 backend)")
    return {"differs": "; ".join(why)} if why else {"equivalent": True}

