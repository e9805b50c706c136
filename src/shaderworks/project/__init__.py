"""Project folders: the ``shaderworks.toml`` schema, loading, and the starter scaffold.

:func:`load_project` reads and checks a project; :func:`json_schema` is the JSON Schema of
its file for editors (``shaderworks schema`` prints it); :class:`ProjectFile` is the
pydantic model of the file as written.
"""

from shaderworks.project.fileformat import ProjectFile, json_schema
from shaderworks.project.scaffold import new_project
from shaderworks.project.schema import (
    BLEND_MODES,
    BUILTIN_MESHES,
    COLOR_FORMATS,
    CULL_MODES,
    MESH_SUFFIXES,
    PRIMITIVES,
    PROJECT_FILE,
    SCREEN,
    Attachment,
    Camera,
    InputRef,
    Light,
    Model,
    OutputRef,
    Pass,
    Project,
    Target,
    Texture,
    load_project,
)

__all__ = [
    "BLEND_MODES",
    "BUILTIN_MESHES",
    "COLOR_FORMATS",
    "CULL_MODES",
    "MESH_SUFFIXES",
    "PRIMITIVES",
    "PROJECT_FILE",
    "SCREEN",
    "Attachment",
    "Camera",
    "InputRef",
    "Light",
    "Model",
    "OutputRef",
    "Pass",
    "Project",
    "ProjectFile",
    "Target",
    "Texture",
    "json_schema",
    "load_project",
    "new_project",
]
