"""The reference's view of a project: the meshes, model matrices and camera its passes use.

:func:`view_of` hands :mod:`shaderworks.reference` the scene a project's mesh-drawing
passes rasterise in frame 0, so a ray-traced reference sees exactly what the G-buffer saw.
"""

from __future__ import annotations

from collections.abc import Sequence

from ..errors import InputError, did_you_mean
from ..reference.scene import SceneObject, View
from .runner import ProjectRunner
from .schema import Pass


def _draws_mesh(render_pass: Pass) -> bool:
    """A pass that rasterises a mesh (not the fullscreen quad, not attribute-less points)."""
    return not render_pass.fullscreen and render_pass.mesh != "none"


def mesh_passes(runner: ProjectRunner, passes: Sequence[str] | None = None) -> list[Pass]:
    """The passes :func:`view_of` takes (see there), in project order.

    Raises:
        InputError: an unknown pass name, a pass that draws no mesh or into a cube
            target, or a project with no mesh-drawing pass.
    """
    project = runner.project
    by_name = {p.name: p for p in project.passes}
    if passes is not None:
        chosen = []
        for name in passes:
            found = by_name.get(name)
            if found is None:
                close = did_you_mean(name, list(by_name))
                raise InputError(
                    f"the project has no pass {name!r}",
                    place=str(project.file),
                    hint=(close + " " if close else "") + "passes: " + ", ".join(by_name),
                )
            if not _draws_mesh(found):
                raise InputError(
                    f"pass {name!r} draws no mesh (a fullscreen or attribute-less pass)",
                    place=str(project.file),
                    hint="name the passes that draw the scene's meshes (e.g. the G-buffer pass)",
                )
            chosen.append(found)
    else:
        drawing = [
            p for p in project.passes if _draws_mesh(p) and not project.targets[p.target].cube
        ]
        if not drawing:
            raise InputError(
                "the project has no pass that draws a mesh: nothing for the reference to trace",
                place=str(project.file),
                hint="the reference traces the meshes of passes with a vertex shader and a mesh",
            )
        target = drawing[0].target
        chosen = [p for p in drawing if p.target == target]
    for p in chosen:
        if project.targets[p.target].cube:
            raise InputError(
                f"pass {p.name!r} draws into the cube target {p.target!r}: six views, not one",
                place=str(project.file),
                hint="name the passes that draw the camera's view",
            )
    return chosen


def view_of(runner: ProjectRunner, passes: Sequence[str] | None = None) -> View:
    """The reference :class:`~shaderworks.reference.View` of a project's frame 0.

    The objects are the meshes and model matrices of ``passes`` (names; default: every
    pass that draws a mesh other than the fullscreen quad into the first such pass's
    target), the camera is the one the passes get (the project's, or the runner's
    override), the size that target's.
    """
    chosen = mesh_passes(runner, passes)
    state = runner.frame_state(0, runner.project.fps)
    objects = tuple(SceneObject(runner.mesh(p), p.model.matrix()) for p in chosen)
    size = runner.project.targets[chosen[0].target].size
    return View(objects, state.camera, size)
