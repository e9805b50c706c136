"""Cameras and transformation matrices (pure NumPy, no GL).

Matrices are 4x4 ``float32`` in the mathematical convention: column vectors, so a point
moves as ``p_clip = P @ V @ M @ p``. The GL layer transposes them when uploading (or
uploads with ``transpose=True``). Everything is OpenGL style: right-handed world, the
camera looks down its -z axis with +y up, and the perspective/orthographic projections
map the view volume to the clip cube with depth in [-1, 1] (near -> -1, far -> +1).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING, Any

import numpy as np

from ..errors import InputError, did_you_mean

if TYPE_CHECKING:
    from .mesh import Mesh

Vec3 = tuple[float, float, float]


def _vec3(value: Any, what: str, place: str = "camera") -> Vec3:
    """Coerce to a tuple of three finite floats or raise :class:`InputError`."""
    try:
        arr = np.asarray(value, dtype=np.float64).reshape(-1)
    except (TypeError, ValueError):
        arr = np.zeros(0)
    if arr.shape != (3,) or not np.isfinite(arr).all():
        raise InputError(f"{what} must be three finite numbers, got {value!r}", place=place)
    return (float(arr[0]), float(arr[1]), float(arr[2]))


def _unit(v: np.ndarray) -> np.ndarray:
    return v / np.linalg.norm(v)


def look_at(
    eye: Sequence[float], target: Sequence[float], up: Sequence[float] = (0, 1, 0)
) -> np.ndarray:
    """View matrix (gluLookAt): world -> camera space, camera at ``eye`` looking at ``target``.

    Raises:
        InputError: ``eye == target``, or ``up`` parallel to the viewing direction.
    """
    e = np.asarray(_vec3(eye, "eye"))
    t = np.asarray(_vec3(target, "target"))
    u = np.asarray(_vec3(up, "up"))
    forward = t - e
    if np.linalg.norm(forward) < 1e-12:
        raise InputError("eye and target are the same point", hint="move the eye away")
    f = _unit(forward)
    side = np.cross(f, u)
    if np.linalg.norm(side) < 1e-9 * max(float(np.linalg.norm(u)), 1e-300):
        raise InputError(
            f"up {_show_vector(u)} is parallel to the viewing direction {_show_vector(f)}",
            hint="choose another up vector, e.g. up=0,0,1",
        )
    s = _unit(side)
    v = np.cross(s, f)
    m = np.eye(4)
    m[0, :3], m[1, :3], m[2, :3] = s, v, -f
    m[:3, 3] = -m[:3, :3] @ e
    return m.astype(np.float32)


def perspective(fov_y: float, aspect: float, near: float, far: float) -> np.ndarray:
    """OpenGL perspective projection (gluPerspective); ``fov_y`` in degrees."""
    _check_frustum(fov_y, aspect, near, far)
    f = 1.0 / math.tan(math.radians(fov_y) / 2.0)
    m = np.zeros((4, 4))
    m[0, 0] = f / aspect
    m[1, 1] = f
    m[2, 2] = (far + near) / (near - far)
    m[2, 3] = 2.0 * far * near / (near - far)
    m[3, 2] = -1.0
    return m.astype(np.float32)


def orthographic(
    left: float, right: float, bottom: float, top: float, near: float, far: float
) -> np.ndarray:
    """OpenGL orthographic projection (glOrtho): the box maps to the clip cube."""
    if right == left or top == bottom or far == near:
        raise InputError(
            "orthographic box has zero size",
            hint=f"left={left}, right={right}, bottom={bottom}, top={top}, near={near}, far={far}",
        )
    m = np.eye(4)
    m[0, 0] = 2.0 / (right - left)
    m[1, 1] = 2.0 / (top - bottom)
    m[2, 2] = -2.0 / (far - near)
    m[0, 3] = -(right + left) / (right - left)
    m[1, 3] = -(top + bottom) / (top - bottom)
    m[2, 3] = -(far + near) / (far - near)
    return m.astype(np.float32)


def normal_matrix(model_view: np.ndarray) -> np.ndarray:
    """3x3 inverse transpose of the upper-left of a 4x4 matrix: transforms normals."""
    m = np.asarray(model_view, dtype=np.float64)[:3, :3]
    try:
        return np.linalg.inv(m).T.astype(np.float32)
    except np.linalg.LinAlgError:
        raise InputError(
            "matrix is singular (zero scale?): normals cannot be transformed"
        ) from None


def _rotation(axis: Sequence[float], angle_deg: float) -> np.ndarray:
    """3x3 rotation by ``angle_deg`` about ``axis`` (right-hand rule), float64."""
    a = np.asarray(axis, dtype=np.float64)
    norm = np.linalg.norm(a)
    if norm < 1e-12:
        raise InputError("rotation axis has zero length")
    x, y, z = a / norm
    c, s = math.cos(math.radians(angle_deg)), math.sin(math.radians(angle_deg))
    k = np.array([[0, -z, y], [z, 0, -x], [-y, x, 0]])
    return np.eye(3) * c + s * k + (1 - c) * np.outer([x, y, z], [x, y, z])


def transform(
    translate: Sequence[float] = (0.0, 0.0, 0.0),
    rotate_deg: Sequence[float] = (0.0, 0.0, 0.0),
    scale: float | Sequence[float] = 1.0,
) -> np.ndarray:
    """Model matrix ``T @ Rz @ Ry @ Rx @ S``: scale, then rotate about x, y, z, then move.

    ``rotate_deg`` are angles in degrees about the world axes (applied x first); ``scale``
    is uniform or per axis.
    """
    t = _vec3(translate, "translate", "transform")
    rx, ry, rz = _vec3(rotate_deg, "rotate_deg", "transform")
    scale_arr = np.asarray(scale, dtype=np.float64).reshape(-1)
    if scale_arr.size == 1:
        scale_arr = np.repeat(scale_arr, 3)
    scale_v = _vec3(scale_arr, "scale", "transform")
    rot = _rotation((0, 0, 1), rz) @ _rotation((0, 1, 0), ry) @ _rotation((1, 0, 0), rx)
    m = np.eye(4)
    m[:3, :3] = rot * np.asarray(scale_v)[None, :]
    m[:3, 3] = t
    return m.astype(np.float32)


def _check_frustum(fov_y: float, aspect: float, near: float, far: float) -> None:
    if not (0.0 < fov_y < 180.0):
        raise InputError(f"field of view {fov_y} must be between 0 and 180 degrees")
    if not (aspect > 0.0 and math.isfinite(aspect)):
        raise InputError(f"aspect ratio {aspect} must be positive")
    if not (0.0 < near < far and math.isfinite(far)):
        raise InputError(f"need 0 < near < far, got near={near}, far={far}")


@dataclass(frozen=True)
class Camera:
    """A perspective camera: position, point looked at, up hint and vertical field of view."""

    eye: Vec3 = (0.0, 0.0, 3.0)
    target: Vec3 = (0.0, 0.0, 0.0)
    up: Vec3 = (0.0, 1.0, 0.0)
    fov_y: float = 45.0  # degrees, vertical
    near: float = 0.1
    far: float = 100.0

    def __post_init__(self) -> None:
        # frozen dataclass: normalise through object.__setattr__
        object.__setattr__(self, "eye", _vec3(self.eye, "eye"))
        object.__setattr__(self, "target", _vec3(self.target, "target"))
        object.__setattr__(self, "up", _vec3(self.up, "up"))
        object.__setattr__(self, "fov_y", float(self.fov_y))
        object.__setattr__(self, "near", float(self.near))
        object.__setattr__(self, "far", float(self.far))
        _check_frustum(self.fov_y, 1.0, self.near, self.far)

    def view_matrix(self) -> np.ndarray:
        """World -> camera matrix (4x4 float32, column vectors)."""
        return look_at(self.eye, self.target, self.up)

    def projection_matrix(self, aspect: float) -> np.ndarray:
        """Perspective projection for a viewport of ``width / height = aspect``."""
        return perspective(self.fov_y, aspect, self.near, self.far)

    def view_projection(self, aspect: float) -> np.ndarray:
        """``projection @ view`` (world -> clip)."""
        return self.projection_matrix(aspect) @ self.view_matrix()

    @property
    def direction(self) -> np.ndarray:
        """Unit viewing direction (from eye to target), float64 (3,)."""
        return _unit(np.subtract(self.target, self.eye))

    @property
    def distance(self) -> float:
        """Distance from eye to target."""
        return float(np.linalg.norm(np.subtract(self.target, self.eye)))

    @classmethod
    def framing(
        cls,
        mesh_or_bounds: Mesh | tuple[Sequence[float], Sequence[float]],
        *,
        direction: Sequence[float] = (0.0, 0.0, 1.0),
        fov_y: float = 45.0,
        margin: float = 1.1,
        aspect: float = 1.0,
        up: Sequence[float] = (0.0, 1.0, 0.0),
    ) -> Camera:
        """A camera looking at the bounds' centre from ``direction`` that fits it in view.

        The bounding sphere (a mesh's :attr:`~Mesh.radius`, or half the box diagonal),
        enlarged by ``margin``, fits the narrower of the vertical field and the horizontal
        one (``aspect`` = width / height). ``direction`` points from the centre towards the
        eye (default +z: looking down -z). near/far bracket the sphere with room to spare.
        """
        center, radius = _bounding_sphere(mesh_or_bounds)
        d = np.asarray(_vec3(direction, "direction"))
        if np.linalg.norm(d) < 1e-12:
            raise InputError("framing direction has zero length")
        d = _unit(d)
        if not margin > 0:
            raise InputError(f"margin {margin} must be positive")
        _check_frustum(fov_y, aspect, 1.0, 2.0)
        half_v = math.radians(fov_y) / 2.0
        half_h = math.atan(math.tan(half_v) * aspect)
        half = min(half_v, half_h)
        r = max(radius, 1e-6) * margin
        dist = r / math.sin(half)
        eye = center + d * dist
        up_v = np.asarray(_vec3(up, "up"))
        if np.linalg.norm(np.cross(d, up_v)) < 1e-6 * np.linalg.norm(up_v):
            # looking straight along up (e.g. from above): any perpendicular will do
            up_v = np.array([0.0, 0.0, -1.0]) if abs(d[2]) < 0.9 else np.array([0.0, 1.0, 0.0])
        near = (dist - r) * 0.5  # dist > r always, since sin(half) < 1
        far = (dist + r) * 1.5
        return cls(tuple(eye), tuple(center), tuple(up_v), float(fov_y), near, far)

    def orbit(self, angle_deg: float, axis: Sequence[float] = (0.0, 1.0, 0.0)) -> Camera:
        """Turntable: the camera with its eye rotated ``angle_deg`` about ``axis`` through
        the target (right-hand rule). The up vector turns along, so orbiting over a pole
        never flips the view; about the default y axis it stays (0, 1, 0)."""
        rot = _rotation(axis, angle_deg)
        target = np.asarray(self.target)
        eye = target + rot @ (np.asarray(self.eye) - target)
        up = rot @ np.asarray(self.up)
        return replace(self, eye=tuple(eye), up=tuple(up))


def _bounding_sphere(obj: Any) -> tuple[np.ndarray, float]:
    """(centre, radius) of a Mesh (its bounding sphere) or of a ``(min, max)`` box."""
    if hasattr(obj, "positions") and hasattr(obj, "radius"):
        return np.asarray(obj.center, np.float64), float(obj.radius)
    try:
        lo, hi = (np.asarray(v, dtype=np.float64).reshape(3) for v in obj)
    except (TypeError, ValueError):
        raise InputError(
            f"cannot frame {type(obj).__name__}: expected a Mesh or (min, max) bounds"
        ) from None
    return (lo + hi) / 2.0, float(np.linalg.norm(hi - lo) / 2.0)


_CAMERA_FORM = (
    "eye=X,Y,Z;target=X,Y,Z;up=X,Y,Z;fov=DEG;near=N;far=F (any subset), or X,Y,Z for the eye"
)
_CAMERA_KEYS = ("eye", "target", "up", "fov", "fov_y", "near", "far")


def parse_camera(text: str, *, base: Camera | None = None, place: str = "--camera") -> Camera:
    """Parse a command-line camera, e.g. ``"eye=0,1,3;target=0,0,0;fov=40"`` or ``"0,1,3"``.

    Parts missing from ``text`` keep their values from ``base`` (default :class:`Camera`).

    Raises:
        InputError: naming the bad part, with the accepted form as the hint.
    """
    camera = base if base is not None else Camera()
    values: dict[str, Any] = {}
    text = text.strip()
    if not text:
        raise InputError("empty camera", hint=f"accepted form: {_CAMERA_FORM}", place=place)
    parts = [p.strip() for p in text.split(";") if p.strip()]
    if len(parts) == 1 and "=" not in parts[0]:
        parts = [f"eye={parts[0]}"]
    for part in parts:
        key, sep, raw = part.partition("=")
        key = key.strip().lower()
        if not sep:
            raise InputError(
                f"camera part {part!r} is not key=value",
                hint=f"accepted form: {_CAMERA_FORM}",
                place=place,
            )
        if key not in _CAMERA_KEYS:
            close = did_you_mean(key, _CAMERA_KEYS)
            hint = f"{close + ' ' if close else ''}accepted form: {_CAMERA_FORM}"
            raise InputError(f"unknown camera key {key!r} in {part!r}", hint=hint, place=place)
        field = "fov_y" if key == "fov" else key
        try:
            numbers = [float(x) for x in raw.split(",")]
        except ValueError:
            numbers = []
        want = 3 if field in ("eye", "target", "up") else 1
        if len(numbers) != want or not all(math.isfinite(x) for x in numbers):
            shape = "three numbers X,Y,Z" if want == 3 else "one number"
            raise InputError(
                f"camera part {part!r}: {key} needs {shape}",
                hint=f"accepted form: {_CAMERA_FORM}",
                place=place,
            )
        values[field] = tuple(numbers) if want == 3 else numbers[0]
    try:
        result = replace(camera, **values)
        result.view_matrix()  # catches eye == target and up parallel to the view
    except InputError as exc:
        detail = f"{exc.hint}; accepted form: {_CAMERA_FORM}" if exc.hint else None
        raise InputError(
            f"camera {text!r}: {exc.message}",
            hint=detail or f"accepted form: {_CAMERA_FORM}",
            place=place,
        ) from None
    return result


def _show_vector(vector: np.ndarray) -> str:
    """``(0, 1, 0)``: plain numbers for messages (not NumPy reprs)."""
    return "(" + ", ".join(f"{float(x):.6g}" for x in vector) + ")"


def camera_option(value: object, place: str = "camera") -> Camera | None:
    """A ``camera=`` option as a :class:`Camera`: None, a Camera, or a camera string
    (:func:`parse_camera`); anything else is an :class:`InputError` naming ``place``."""
    if value is None or isinstance(value, Camera):
        return value
    if isinstance(value, str):
        return parse_camera(value, place=place)
    raise InputError(
        f"expected a Camera or a camera string, got {type(value).__name__} {value!r}",
        place=place,
        hint="camera='eye=0,0,3;target=0,0,0;fov=45' or sw.Camera(eye=(0, 0, 3))",
    )
