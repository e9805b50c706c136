"""The SSAO measurement scenes of issue 12 and how an SSAO project is run on them.

Three scenes live under ``benchmarks/ao_scenes/`` (meshes written by
``ao_scenes/make_meshes.py``): ``knot`` (a torus knot lying just above a floor), ``corner``
(a floor, two walls and three boxes) and ``vase`` (a vase on a floor). Each is a project of
one G-buffer pass into the target ``gbuffer``: ``position`` (camera-space xyz, w = 1 where
covered) and ``normal`` (camera-space unit normal), both rgba32f, and its depth texture.

An SSAO method is a project with the same ``gbuffer`` target (its own passes drawing into it
make the picture of its example) followed by its AO passes. :func:`with_scene` swaps the
method's G-buffer passes and camera for a scene's, so every method is measured on the same
pixels, which :func:`load_scene`'s :class:`~shaderworks.reference.View` traces.
"""

from __future__ import annotations

import os
from collections.abc import Mapping
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

import numpy as np

from shaderworks.errors import InputError
from shaderworks.project.runner import ProjectRunner
from shaderworks.project.schema import Project, load_project

HERE = Path(__file__).resolve().parent
SCENE_DIR = HERE / "ao_scenes"
# scene name -> the feeler length R (world units) it is measured at
SCENES: dict[str, float] = {"knot": 0.5, "corner": 0.6, "vase": 0.6}
GBUFFER = "gbuffer"


@dataclass(frozen=True)
class AOScene:
    """A measurement scene: its project folder, R, and (from :func:`load_scene`) its view."""

    name: str
    folder: Path
    radius: float
    size: tuple[int, int]
    view: Any  # shaderworks.reference.View


def scene_folder(name: str) -> Path:
    """The project folder of scene ``name`` (one of :data:`SCENES`)."""
    if name not in SCENES:
        raise InputError(f"unknown AO scene {name!r}", hint="scenes: " + ", ".join(SCENES))
    return SCENE_DIR / name


def load_scene(name: str, size: tuple[int, int] | None = None) -> AOScene:
    """Scene ``name`` at ``size`` (default: the project's), with the reference View of it:
    the same mesh, model matrix and camera its G-buffer pass draws."""
    from shaderworks.project.views import view_of

    folder = scene_folder(name)
    runner = ProjectRunner.open(folder, size=size)
    view = view_of(runner)
    return AOScene(name, folder, SCENES[name], runner.project.size, view)


def scene_project(method: str | os.PathLike[str], scene: str, size: tuple[int, int]) -> Project:
    """The project of ``method`` (a folder) with its G-buffer passes, ``gbuffer`` target and
    camera replaced by scene ``scene``'s, at ``size``.

    The method's passes that draw into ``gbuffer`` are dropped; the scene's go where the
    first of them was. Everything else (textures, other targets, AO passes) stays.
    """
    from shaderworks.project.runner import resize_project

    base = load_project(method)
    sc = load_project(scene_folder(scene))
    if GBUFFER not in base.targets:
        raise InputError(
            f"{method}: the project has no target {GBUFFER!r} to measure on",
            hint="give its G-buffer target the scene layout: "
            "colors = { position = 'rgba32f', normal = 'rgba32f' }, depth = true",
        )
    scene_passes = [p for p in sc.passes if p.target == GBUFFER]
    passes: list[Any] = []
    placed = False
    for render_pass in base.passes:
        if render_pass.target == GBUFFER:
            if not placed:
                passes.extend(scene_passes)
                placed = True
            continue
        passes.append(render_pass)
    targets = dict(base.targets)
    # the scene's layout at the method's size, so the resize below moves it with the screen
    targets[GBUFFER] = replace(sc.targets[GBUFFER], size=base.size)
    project = replace(base, camera=sc.camera, passes=tuple(passes), targets=targets)
    return resize_project(project, size)


def with_scene(
    method: str | os.PathLike[str],
    scene: str,
    size: tuple[int, int],
    *,
    uniforms: Mapping[str, object] | None = None,
    defines: Mapping[str, object] | None = None,
) -> ProjectRunner:
    """A runner of ``method``'s AO passes on scene ``scene`` (see :func:`scene_project`),
    its R set as the uniform ``Radius`` unless ``uniforms`` say otherwise.

    Raises:
        InputError: a ``Radius`` that is not a positive finite number, an unknown scene, a
            method project without a ``gbuffer`` target.
    """
    from shaderworks.reference.scene import check_radius

    project = scene_project(method, scene, size)
    values: dict[str, object] = {"Radius": SCENES[scene], **(uniforms or {})}
    values["Radius"] = check_radius(values["Radius"], "Radius")  # type: ignore[arg-type]
    return ProjectRunner(project, uniforms=values, defines=defines)


def read_ao(runner: ProjectRunner, name: str) -> np.ndarray:
    """Channel 0 of target attachment ``name`` as (H, W) float32, row 0 on top."""
    return np.asarray(runner.read(name))[..., 0].astype(np.float32)


def covered(runner: ProjectRunner) -> np.ndarray:
    """Where the G-buffer has geometry (position.w == 1)."""
    return np.asarray(runner.read(f"{GBUFFER}.position"))[..., 3] > 0.5
