"""Per-frame state and the predefined uniforms computed from it (no GL here).

A shader that declares one of these names gets it fed automatically. Names follow the lecture
(ShaderEd's ``ModelToWorldMatrix``, ``CameraMatrix``, ``ProjectionMatrix``), plus the usual
companions and the names other tools' users expect: glslViewer and The Book of Shaders
(``u_time``), Shadertoy (``iTime``), LearnOpenGL (``model``, ``view``, ``projection``,
``viewPos``), opengl-tutorial.org (``MVP``), three.js (``modelViewMatrix``) and MDN's WebGL
tutorial (``uModelViewMatrix``), with the ``u_model``/``uModel`` spellings of the LearnOpenGL
names. A name is fed only when the shader's declared type fits (a ``uniform int model`` is
left alone), and a value the user sets wins. Uniform blocks whose members carry these names
are filled too (``gl/blocks.py``).
"""

from __future__ import annotations

import time as _clock
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from shaderworks.scene.camera import Camera
from shaderworks.scene.light import Light


@dataclass
class FrameState:
    """Everything the predefined uniforms are computed from."""

    size: tuple[int, int]
    camera: Camera
    model: np.ndarray = field(default_factory=lambda: np.eye(4, dtype=np.float32))
    time: float = 0.0
    time_delta: float = 1.0 / 30.0
    frame: int = 0
    mouse: tuple[float, float] = (0.0, 0.0)
    lights: list[Light] = field(default_factory=list)
    # (year, month, day, seconds since midnight), local time: Shadertoy's iDate and
    # glslViewer's u_date at time 0: the clock when this process first rendered, so every
    # frame of an animation counts from one start (the shader sees start + time).
    date: tuple[float, float, float, float] = field(default_factory=lambda: start_date())

    @property
    def aspect(self) -> float:
        return self.size[0] / self.size[1]


_START: list[tuple[float, float, float, float]] = []


def start_date() -> tuple[float, float, float, float]:
    """:func:`local_date` when first asked in this process, the same ever after."""
    if not _START:
        _START.append(local_date())
    return _START[0]


def local_date(seconds: float | None = None) -> tuple[float, float, float, float]:
    """(year, month 1-12, day, seconds since midnight) of the local clock."""
    now = _clock.time() if seconds is None else seconds
    t = _clock.localtime(now)
    midnight = t.tm_hour * 3600 + t.tm_min * 60 + t.tm_sec + (now % 1.0)
    return (float(t.tm_year), float(t.tm_mon), float(t.tm_mday), float(midnight))


_CAMERA_MATRICES: dict[tuple[Camera, float], tuple[np.ndarray, np.ndarray]] = {}


def camera_matrices(camera: Camera, aspect: float) -> tuple[np.ndarray, np.ndarray]:
    """(view, projection) in float64, remembered: render loops reuse one camera."""
    key: tuple[Camera, float] | None = (camera, aspect)
    hit: tuple[np.ndarray, np.ndarray] | None
    try:
        hit = _CAMERA_MATRICES.get((camera, aspect))
    except TypeError:  # a camera built with lists is not hashable: just compute
        key, hit = None, None
    if hit is None:
        hit = (
            np.asarray(camera.view_matrix(), dtype=np.float64),
            np.asarray(camera.projection_matrix(aspect), dtype=np.float64),
        )
        if len(_CAMERA_MATRICES) > 256:
            _CAMERA_MATRICES.clear()
        if key is not None:
            _CAMERA_MATRICES[key] = hit
    return hit


class FrameMatrices:
    """Matrices derived from a :class:`FrameState`, computed once per frame on demand."""

    def __init__(self, state: FrameState) -> None:
        self.state = state
        self.model = np.asarray(state.model, dtype=np.float64)
        self.view, self.projection = camera_matrices(state.camera, state.aspect)
        self.model_view = self.view @ self.model
        self.view_projection = self.projection @ self.view
        self.mvp = self.projection @ self.model_view

    def normal_matrix(self, m: np.ndarray) -> np.ndarray:
        """Inverse transpose of the upper 3x3: normals stay perpendicular under scaling."""
        return np.linalg.inv(m[:3, :3]).T


def _light(state: FrameState) -> Light:
    if state.lights:
        return state.lights[0]
    return default_light(state.camera)


_DEFAULT_LIGHTS: dict[Camera, Light] = {}


def _cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return np.array(
        [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
    )


def default_light(camera: Camera) -> Light:
    """A key light above, right of and behind the camera, so default renders look lit."""
    try:
        light = _DEFAULT_LIGHTS.get(camera)
    except TypeError:
        return _default_light(camera)
    if light is None:
        light = _default_light(camera)
        if len(_DEFAULT_LIGHTS) > 256:
            _DEFAULT_LIGHTS.clear()
        _DEFAULT_LIGHTS[camera] = light
    return light


def _default_light(camera: Camera) -> Light:
    eye = np.asarray(camera.eye, dtype=np.float64)
    target = np.asarray(camera.target, dtype=np.float64)
    forward = target - eye
    distance = float(np.linalg.norm(forward)) or 1.0
    forward /= distance
    up = np.asarray(camera.up, dtype=np.float64)
    right = _cross(forward, up)
    right /= np.linalg.norm(right) or 1.0
    true_up = _cross(right, forward)
    position = eye + (right + true_up) * 0.6 * distance
    return Light(position=(float(position[0]), float(position[1]), float(position[2])))


# name -> (GLSL type, function of the frame's matrices)
Provider = Callable[[FrameMatrices], object]


def _m(attr: str) -> Provider:
    return lambda fm: getattr(fm, attr)


def _inv(attr: str) -> Provider:
    return lambda fm: np.linalg.inv(getattr(fm, attr))


_MODEL, _VIEW, _PROJ = _m("model"), _m("view"), _m("projection")
_MV, _VP, _MVP = _m("model_view"), _m("view_projection"), _m("mvp")


def _normal_mv(fm: FrameMatrices) -> np.ndarray:
    return fm.normal_matrix(fm.model_view)


def _normal_model(fm: FrameMatrices) -> np.ndarray:
    return fm.normal_matrix(fm.model)


def _eye(fm: FrameMatrices) -> tuple[float, ...]:
    return tuple(float(v) for v in fm.state.camera.eye)


def _resolution(fm: FrameMatrices) -> tuple[float, float]:
    return (float(fm.state.size[0]), float(fm.state.size[1]))


def _light_pos(fm: FrameMatrices) -> tuple[float, ...]:
    return tuple(float(v) for v in _light(fm.state).position)


def _light_color(fm: FrameMatrices) -> tuple[float, ...]:
    light = _light(fm.state)
    return tuple(float(c) * light.intensity for c in light.color)


def _frame_rate(fm: FrameMatrices) -> float:
    delta = float(fm.state.time_delta)
    return 1.0 / delta if delta > 0.0 else 0.0


def _date(fm: FrameMatrices) -> tuple[float, float, float, float]:
    """The start date with the frame's time added: a clock that runs with --time/--fps."""
    year, month, day, seconds = fm.state.date
    return (year, month, day, seconds + float(fm.state.time))


def _shadertoy_date(fm: FrameMatrices) -> tuple[float, float, float, float]:
    year, month, day, seconds = _date(fm)
    return (year, month - 1.0, day, seconds)  # Shadertoy counts months from 0 (JavaScript)


def _time(fm: FrameMatrices) -> float:
    return float(fm.state.time)


# LearnOpenGL's names, also spelt u_model and uModel (engines and tutorials use all three).
_ENGINE_NAMES: dict[str, tuple[str, Provider]] = {
    "model": ("mat4", _MODEL),
    "view": ("mat4", _VIEW),
    "projection": ("mat4", _PROJ),
    # world space: LearnOpenGL lights in world space (FragPos = model * aPos)
    "normalMatrix": ("mat3", _normal_model),
    "modelView": ("mat4", _MV),
    "viewProjection": ("mat4", _VP),
    "mvp": ("mat4", _MVP),
    "viewPos": ("vec3", _eye),
    "cameraPos": ("vec3", _eye),
    "camPos": ("vec3", _eye),  # LearnOpenGL's PBR chapters
    "viewPosition": ("vec3", _eye),  # LearnOpenGL's area-light chapters
    "eyePos": ("vec3", _eye),
    "lightPos": ("vec3", _light_pos),
    "lightColor": ("vec3", _light_color),
    "time": ("float", _time),
    "resolution": ("vec2", _resolution),
}


def _spellings(names: dict[str, tuple[str, Provider]]) -> dict[str, tuple[str, Provider]]:
    out: dict[str, tuple[str, Provider]] = {}
    for name, entry in names.items():
        capital = name[0].upper() + name[1:]
        out[name] = entry
        out["u_" + name] = entry
        out["u" + capital] = entry
    return out


BUILTIN_UNIFORMS: dict[str, tuple[str, Provider]] = {
    # the lecture's (ShaderEd-style) names
    "ModelToWorldMatrix": ("mat4", _MODEL),
    "CameraMatrix": ("mat4", _VIEW),
    "ProjectionMatrix": ("mat4", _PROJ),
    "ViewProjectionMatrix": ("mat4", _VP),
    "ModelViewMatrix": ("mat4", _MV),
    "ModelViewProjectionMatrix": ("mat4", _MVP),
    "NormalMatrix": ("mat3", _normal_mv),
    "ModelNormalMatrix": ("mat3", _normal_model),
    "WorldToModelMatrix": ("mat4", _inv("model")),
    "CameraToWorldMatrix": ("mat4", _inv("view")),
    "InverseProjectionMatrix": ("mat4", _inv("projection")),
    "CameraPosition": ("vec3", _eye),
    "LightPos": ("vec3", _light_pos),
    "LightPosition": ("vec3", _light_pos),
    "LightColor": ("vec3", _light_color),
    "Time": ("float", lambda fm: float(fm.state.time)),
    "TimeDelta": ("float", lambda fm: float(fm.state.time_delta)),
    "Frame": ("int", lambda fm: int(fm.state.frame)),
    "FrameIndex": ("int", lambda fm: int(fm.state.frame)),
    "Resolution": ("vec2", _resolution),
    "ViewportSize": ("vec2", _resolution),
    "Mouse": ("vec2", lambda fm: tuple(map(float, fm.state.mouse))),
    # glslViewer / Book of Shaders
    "u_time": ("float", lambda fm: float(fm.state.time)),
    "u_delta": ("float", lambda fm: float(fm.state.time_delta)),
    "u_frame": ("int", lambda fm: int(fm.state.frame)),
    "u_resolution": ("vec2", _resolution),
    "u_mouse": ("vec2", lambda fm: tuple(map(float, fm.state.mouse))),
    "u_camera": ("vec3", _eye),
    "u_light": ("vec3", _light_pos),
    "u_modelMatrix": ("mat4", _MODEL),
    "u_viewMatrix": ("mat4", _VIEW),
    "u_projectionMatrix": ("mat4", _PROJ),
    "u_modelViewProjectionMatrix": ("mat4", _MVP),
    "u_normalMatrix": ("mat3", _normal_mv),
    "u_cameraPosition": ("vec3", _eye),
    "u_date": ("vec4", _date),
    # LearnOpenGL and engines (u_normalMatrix stays glslViewer's: view space)
    **{k: v for k, v in _spellings(_ENGINE_NAMES).items() if k != "u_normalMatrix"},
    # opengl-tutorial.org
    "MVP": ("mat4", _MVP),
    "M": ("mat4", _MODEL),  # tutorial 8 on: MVP, V and M
    "V": ("mat4", _VIEW),
    "LightPosition_worldspace": ("vec3", _light_pos),
    # MDN's WebGL tutorial (its uNormalMatrix is the uModel spelling of normalMatrix: world)
    "uModelViewMatrix": ("mat4", _MV),
    "uProjectionMatrix": ("mat4", _PROJ),
    "uModelMatrix": ("mat4", _MODEL),
    "uViewMatrix": ("mat4", _VIEW),
    # three.js ShaderMaterial (normalMatrix is LearnOpenGL's above)
    "modelMatrix": ("mat4", _MODEL),
    "viewMatrix": ("mat4", _VIEW),
    "projectionMatrix": ("mat4", _PROJ),
    "modelViewMatrix": ("mat4", _MV),
    "cameraPosition": ("vec3", _eye),
    # Shadertoy
    "iTime": ("float", lambda fm: float(fm.state.time)),
    "iTimeDelta": ("float", lambda fm: float(fm.state.time_delta)),
    "iFrame": ("int", lambda fm: int(fm.state.frame)),
    "iResolution": ("vec3", lambda fm: (*_resolution(fm), 1.0)),
    "iMouse": ("vec4", lambda fm: (*map(float, fm.state.mouse), 0.0, 0.0)),
    "iGlobalTime": ("float", _time),  # Shadertoy's name for iTime before 2017
    "iFrameRate": ("float", _frame_rate),
    "iDate": ("vec4", _shadertoy_date),
    "iSampleRate": ("float", lambda fm: 44100.0),
    # what the legacy up-converter declares for gl_ModelViewMatrix and friends
    "sw_ModelViewMatrix": ("mat4", _MV),
    "sw_ModelViewProjectionMatrix": ("mat4", _MVP),
    "sw_ProjectionMatrix": ("mat4", _PROJ),
    "sw_NormalMatrix": ("mat3", _normal_mv),
    "sw_ModelViewMatrixInverse": ("mat4", _inv("model_view")),
    "sw_ModelViewProjectionMatrixInverse": ("mat4", _inv("mvp")),
    "sw_ProjectionMatrixInverse": ("mat4", _inv("projection")),
    "sw_ModelViewMatrixTranspose": ("mat4", lambda fm: fm.model_view.T),
    "sw_ModelViewProjectionMatrixTranspose": ("mat4", lambda fm: fm.mvp.T),
    "sw_ProjectionMatrixTranspose": ("mat4", lambda fm: fm.projection.T),
}


def builtin_value(name: str, matrices: FrameMatrices, *, camera_active: bool = True) -> object:
    """The value of predefined uniform ``name`` for this frame.

    The lecture's vertex shader computes ``ProjectionMatrix * ModelToWorldMatrix * p`` and
    never uses ``CameraMatrix``; when a program does not use ``CameraMatrix``, its
    ``ProjectionMatrix`` therefore includes the camera (world-to-clip), so that listing renders
    the scene as intended. Programs that do use ``CameraMatrix`` get the pure projection.
    """
    if name == "ProjectionMatrix" and not camera_active:
        return matrices.view_projection
    return BUILTIN_UNIFORMS[name][1](matrices)


# Built-ins whose missing components are 1 when a shader declares them wider: a resolution's
# third component is Shadertoy's pixel aspect ratio (1), a position's w is 1 (a point), a
# colour's alpha is 1. Every other built-in is extended with 0 (iMouse's click position).
_FILL_ONE = frozenset(
    name
    for name, (glsl_type, _) in BUILTIN_UNIFORMS.items()
    if glsl_type == "vec3" or name in ("Resolution", "ViewportSize", "u_resolution")
)


def builtin_fill(name: str) -> float:
    """The value of the components a built-in lacks when it is declared with more of them."""
    return 1.0 if name in _FILL_ONE else 0.0


_PROVIDER_MEANINGS: dict[Provider, str] = {
    _MODEL: "the model matrix (the project's model transform; identity by default)",
    _VIEW: "the camera's view matrix (--camera, --turntable)",
    _PROJ: "the camera's projection matrix (--camera fov, the render's aspect)",
    _MV: "model-view matrix (model, then --camera)",
    _VP: "view-projection matrix (--camera)",
    _MVP: "model-view-projection matrix (model, --camera)",
    _normal_mv: "normal matrix of the model-view matrix (view space)",
    _normal_model: "normal matrix of the model matrix (world space)",
    _eye: "the camera position (--camera eye)",
    _light_pos: "the first light's position (project [[lights]]; default: above the camera)",
    _light_color: "the first light's colour times its intensity",
    _resolution: "the render size in pixels (--size)",
    _time: "the time in seconds (--time; advances per frame)",
    _frame_rate: "frames per second (--fps)",
    _shadertoy_date: "the local date: year, month 0-11, day, seconds since midnight (plus the "
    "time)",
    _date: "the local date: year, month 1-12, day, seconds since midnight (plus the time)",
}
_NAME_MEANINGS = {
    "TimeDelta": "seconds between frames (1 / --fps)",
    "Frame": "the frame number (0 for a still)",
    "Mouse": "the mouse position in pixels (0,0 headless)",
    "iResolution": "the render size in pixels, and 1 (pixel aspect)",
    "iMouse": "Shadertoy's mouse: position and click (zeros headless)",
    "iSampleRate": "the audio sample rate, 44100",
    "ProjectionMatrix": "the projection matrix, times the camera when CameraMatrix is unused",
    "WorldToModelMatrix": "the inverse of the model matrix",
    "CameraToWorldMatrix": "the inverse of the camera's view matrix",
    "InverseProjectionMatrix": "the inverse of the projection matrix",
}
_SAME_AS = {
    "time": ("Time", "u_time", "iTime"),
    "TimeDelta": ("u_delta", "iTimeDelta"),
    "Frame": ("FrameIndex", "u_frame", "iFrame"),
    "Mouse": ("u_mouse",),
}


def builtin_meaning(name: str) -> str:
    """What a predefined uniform holds, in words (for ``shaderworks doctor --shader``)."""
    for base, aliases in _SAME_AS.items():
        if name in aliases:
            name = base
            break
    if name in _NAME_MEANINGS:
        return _NAME_MEANINGS[name]
    entry = BUILTIN_UNIFORMS.get(name)
    if entry is None:
        raise KeyError(name)
    meaning = _PROVIDER_MEANINGS.get(entry[1])
    if meaning is not None:
        return meaning
    if name.startswith("sw_"):
        return f"the legacy built-in gl_{name[3:]} (converted)"
    return "computed from the camera and model matrices"
