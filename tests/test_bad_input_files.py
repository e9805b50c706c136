"""Bad input files: images, textures, meshes, shader files and project paths (issue 10).

One table row per bad file (see ``tests/badinput.py``): CLI rows assert exit 2, the message,
no traceback and an unchanged folder; API rows assert a ``ShaderworksError``. Decompression
bombs are tiny files whose header declares a huge picture (nothing large is ever written).
The numeric GL tests below the table check what the fixed loaders give: grey pictures sample
as grey, a file given to a ``samplerCube`` is a cube map, a ``sampler3D`` file a volume.
"""

from __future__ import annotations

import os
import struct
import zlib
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from PIL import Image

from badinput import Case, check_case, parametrize
from shaderworks.errors import InputError, UniformError

# -- files the rows use ---------------------------------------------------------------------


def _png_declaring(width: int, height: int) -> bytes:
    """A valid PNG header that declares width x height grey pixels, with almost no data."""

    def chunk(kind: bytes, data: bytes) -> bytes:
        crc = zlib.crc32(kind + data) & 0xFFFFFFFF
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", crc)

    ihdr = struct.pack(">IIBBBBB", width, height, 8, 0, 0, 0, 0)
    return (
        b"\x89PNG\r\n\x1a\n"
        + chunk(b"IHDR", ihdr)
        + chunk(b"IDAT", zlib.compress(b"\0" * 64))
        + chunk(b"IEND", b"")
    )


def _bmp_declaring(width: int, height: int) -> bytes:
    info = struct.pack("<IiiHHIIiiII", 40, width, height, 1, 24, 0, 0, 2835, 2835, 0, 0)
    return b"BM" + struct.pack("<IHHI", 14 + 40 + 16, 0, 0, 54) + info + b"\0" * 16


def _gif_declaring(width: int, height: int) -> bytes:
    screen = struct.pack("<HHBBB", width, height, 0, 0, 0)
    frame = b"," + struct.pack("<HHHHB", 0, 0, width, height, 0) + b"\x02\x02\x44\x01\x00"
    return b"GIF89a" + screen + frame + b";"


def _png(array: np.ndarray, mode: str | None = None) -> bytes:
    import io

    buffer = io.BytesIO()
    Image.fromarray(array, mode).save(buffer, format="PNG")
    return buffer.getvalue()


def _npy(array: np.ndarray) -> bytes:
    import io

    buffer = io.BytesIO()
    np.save(buffer, array)
    return buffer.getvalue()


BOMB_PNG = _png_declaring(20000, 20000)  # 400 M pixels: over twice Pillow's limit
NEAR_BOMB_PNG = _png_declaring(10000, 10000)  # 100 M: where Pillow only warns
GREY_ALPHA = np.dstack([np.full((4, 4), 102, np.uint8), np.full((4, 4), 153, np.uint8)])
SMALL_PNG = _png(np.full((4, 4, 3), 200, np.uint8))
PANORAMA = np.zeros((16, 32, 3), np.uint8)
PANORAMA[:8] = (255, 0, 0)  # the upper half (sky) red, the lower half blue
PANORAMA[8:] = (0, 0, 255)
PANORAMA_PNG = _png(PANORAMA)
GARBAGE = bytes((i * 73 + 41) % 256 for i in range(300))  # not text, not any format
TRUNCATED_GLB = b"glTF\x02\x00\x00\x00\x00\x10\x00\x00"
TRUNCATED_PLY = (
    "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
    "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
    "0 0 0\n1 0\n"
)
NAN_OBJ = "v nan 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"
PARTLY_NAN_OBJ = "v nan 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 3\nf 2 4 3\n"

FRAG = "#version 330\nout vec4 color;\nvoid main() { color = vec4(1.0); }\n"
VERT = "#version 330\nin vec3 vPosition;\nvoid main() { gl_Position = vec4(vPosition, 1.0); }\n"
TEX_FRAG = (
    "#version 330\nuniform sampler2D tex;\nin vec2 uv;\nout vec4 color;\n"
    "void main() { color = texture(tex, uv); }\n"
)
CUBE_FRAG = (
    "#version 330\nuniform samplerCube env;\nin vec2 uv;\nout vec4 color;\n"
    "void main() { color = texture(env, vec3(uv * 2.0 - 1.0, 1.0)); }\n"
)
VOLUME_FRAG = (
    "#version 330\nuniform sampler3D vol;\nin vec2 uv;\nout vec4 color;\n"
    "void main() { color = texture(vol, vec3(uv, 0.5)); }\n"
)
INT_FRAG = (
    "#version 330\nuniform isampler2D itex;\nout vec4 color;\n"
    "void main() { color = vec4(texelFetch(itex, ivec2(0), 0)); }\n"
)
ARRAY_FRAG = (
    "#version 330\nuniform sampler2DArray layers;\nin vec2 uv;\nout vec4 color;\n"
    "void main() { color = texture(layers, vec3(uv, 0.0)); }\n"
)
ATTRIBUTELESS_VERT = "#version 330\nvoid main() { gl_Position = vec4(0.0, 0.0, 0.0, 1.0); }\n"


def project(fragment: str = TEX_FRAG, *, extra: str = "", pass_extra: str = "") -> dict:
    """Files of a project in folder ``p``: one fullscreen pass sampling what ``extra`` binds."""
    toml = f'[project]\nsize = [8, 8]\n{extra}\n[[passes]]\nfragment = "s.frag"\n{pass_extra}\n'
    return {"p/shaderworks.toml": toml, "p/s.frag": fragment}


def fifo(name: str) -> Callable[[Path], None]:
    def make(folder: Path) -> None:
        os.mkfifo(folder / name)

    return make


def folder(name: str) -> Callable[[Path], None]:
    def make(base: Path) -> None:
        (base / name).mkdir(parents=True)

    return make


def api(call: Callable[[], Any]) -> Callable[[Path], Any]:
    return lambda _folder: call()


def _sw() -> Any:
    import shaderworks as sw

    return sw


def _texture_for_sampler(path: str, glsl_type: str) -> Any:
    from shaderworks.gl.textures import texture_for_sampler

    return texture_for_sampler(path, glsl_type)


RENDER = ["render", "--fragment", "s.frag", "-o", "x.png"]
MESH_RENDER = ["render", "--vertex", "v.vert", "--fragment", "f.frag", "-o", "x.png", "--mesh"]
MESH_FILES = {"v.vert": VERT, "f.frag": FRAG}
BIND_IMG = 'inputs = { tex = "img" }'
LIMIT = r"20000x20000 = 400,000,000 pixels.*limit of 89,478,485.*SHADERWORKS_MAX_IMAGE_PIXELS"

# -- the table ------------------------------------------------------------------------------

IMAGE_CASES = [
    Case(
        "set-sampler-png-bomb",
        "cli",
        [*RENDER, "--set", "tex=bomb.png"],
        LIMIT,
        files={"s.frag": TEX_FRAG, "bomb.png": BOMB_PNG},
    ),
    Case(
        "set-sampler-png-near-bomb",  # Pillow itself only warns here, then fails on the data
        "cli",
        [*RENDER, "--set", "tex=big.png"],
        r"10000x10000 = 100,000,000 pixels.*limit",
        files={"s.frag": TEX_FRAG, "big.png": NEAR_BOMB_PNG},
    ),
    Case(
        "set-sampler-bmp-bomb",
        "cli",
        [*RENDER, "--set", "tex=bomb.bmp"],
        r"30000x30000 = 900,000,000 pixels.*limit",
        files={"s.frag": TEX_FRAG, "bomb.bmp": _bmp_declaring(30000, 30000)},
    ),
    Case(
        "set-sampler-gif-bomb",
        "cli",
        [*RENDER, "--set", "tex=bomb.gif"],
        r"65535x65535 .* pixels.*limit",
        files={"s.frag": TEX_FRAG, "bomb.gif": _gif_declaring(65535, 65535)},
    ),
    Case(
        "api-sampler-png-bomb",
        "api",
        lambda d: _sw().render(fragment=TEX_FRAG, size=(4, 4), uniforms={"tex": "bomb.png"}),
        LIMIT,
        files={"bomb.png": BOMB_PNG},
    ),
    Case(
        "project-texture-png-bomb",
        "project",
        ["render", "p", "-o", "x.png"],
        r"textures\.img: .*bomb\.png: .*" + LIMIT,
        files={
            **project(extra='[textures.img]\nfile = "bomb.png"', pass_extra=BIND_IMG),
            "p/bomb.png": BOMB_PNG,
        },
    ),
    Case(
        "project-uniform-png-bomb",
        "project",
        ["render", "p", "-o", "x.png"],
        r"uniforms\.tex.*" + LIMIT,
        files={**project(extra='[uniforms]\ntex = "bomb.png"'), "p/bomb.png": BOMB_PNG},
    ),
    Case(
        "project-set-sampler-png-bomb",
        "cli",
        ["render", "p", "-o", "x.png", "--set", "tex=bomb.png"],
        LIMIT,
        files={**project(), "bomb.png": BOMB_PNG},
    ),
    Case(
        "api-render-project-texture-bomb",
        "api",
        lambda d: _sw().render_project("p"),
        r"textures\.img.*" + LIMIT,
        files={
            **project(extra='[textures.img]\nfile = "bomb.png"', pass_extra=BIND_IMG),
            "p/bomb.png": BOMB_PNG,
        },
    ),
    Case(
        "set-sampler-exr-over-lowered-limit",
        "cli",
        [*RENDER, "--set", "tex=small.exr"],
        r"5x3 = 15 pixels, more than the limit of 10 pixels",
        files={"s.frag": TEX_FRAG},
        setup=lambda d: _write_exr(d / "small.exr", np.zeros((3, 5, 3), np.float32)),
    ),
    Case(
        "set-sampler-png-over-lowered-limit",
        "cli",
        [*RENDER, "--set", "tex=small.png"],
        r"4x4 = 16 pixels, more than the limit of 10 pixels.*SHADERWORKS_MAX_IMAGE_PIXELS=16",
        files={"s.frag": TEX_FRAG, "small.png": SMALL_PNG},
    ),
    Case(
        "image-limit-env-not-a-number",
        "cli",
        [*RENDER, "--set", "tex=small.png"],
        r"SHADERWORKS_MAX_IMAGE_PIXELS='lots' is not a number of pixels",
        files={"s.frag": TEX_FRAG, "small.png": SMALL_PNG},
    ),
    Case(
        "set-sampler-wider-than-gl-max-texture-size",
        "cli",
        [*RENDER, "--set", "tex=wide.npy"],
        r"16385x1 texels, larger than this driver's GL_MAX_TEXTURE_SIZE = 16384",
        files={"s.frag": TEX_FRAG, "wide.npy": _npy(np.zeros((1, 16385, 1), np.float32))},
    ),
    Case(
        "project-texture-taller-than-gl-max-texture-size",
        "project",
        ["render", "p", "-o", "x.png"],
        r"textures\.img.*1x16385 texels.*GL_MAX_TEXTURE_SIZE",
        files={
            **project(extra='[textures.img]\nfile = "tall.npy"', pass_extra=BIND_IMG),
            "p/tall.npy": _npy(np.zeros((16385, 1), np.float32)),
        },
    ),
    Case(
        "project-volume-deeper-than-gl-max-3d-texture-size",
        "project",
        ["render", "p", "-o", "x.png"],
        r"textures\.vol.*1x1x2049 texels.*GL_MAX_3D_TEXTURE_SIZE = 2048",
        files={
            **project(
                VOLUME_FRAG,
                extra='[textures.vol]\nkind = "3d"\nfile = "deep.npy"',
                pass_extra='inputs = { vol = "vol" }',
            ),
            "p/deep.npy": _npy(np.zeros((2049, 1, 1), np.float32)),
        },
    ),
]

# Rows that run with environment variables set (id -> variables).
CASE_ENV = {
    "set-sampler-exr-over-lowered-limit": {"SHADERWORKS_MAX_IMAGE_PIXELS": "10"},
    "set-sampler-png-over-lowered-limit": {"SHADERWORKS_MAX_IMAGE_PIXELS": "10"},
    "image-limit-env-not-a-number": {"SHADERWORKS_MAX_IMAGE_PIXELS": "lots"},
    "shader-file-over-size-limit": {"SHADERWORKS_MAX_SHADER_FILE_BYTES": "100"},
}


def _write_exr(path: Path, rgb: np.ndarray) -> None:
    import OpenEXR

    OpenEXR.File({"type": OpenEXR.scanlineimage}, {"RGB": rgb}).write(str(path))


SAMPLER_CASES = [
    Case(
        "project-set-file-to-sampler3d-not-npy",
        "cli",
        ["render", "p", "-o", "x.png", "--set", "vol=pano.png"],
        r"--set.*sampler3D uniform takes a \.npy volume",
        files={**project(VOLUME_FRAG), "pano.png": PANORAMA_PNG},
    ),
    Case(
        "project-set-file-to-isampler2d",
        "cli",
        ["render", "p", "-o", "x.png", "--set", "itex=small.png"],
        r"cannot feed a uniform of type isampler2D",
        files={**project(INT_FRAG), "small.png": SMALL_PNG},
    ),
    Case(
        "project-uniform-file-to-sampler2darray",
        "project",
        ["render", "p", "-o", "x.png"],
        r"uniforms\.layers.*cannot feed a uniform of type sampler2DArray",
        files={**project(ARRAY_FRAG, extra='[uniforms]\nlayers = "a.png"'), "p/a.png": SMALL_PNG},
    ),
    Case(
        "project-uniform-sampler-file-missing",  # was silently ignored (exit 0)
        "project",
        ["render", "p", "-o", "x.png"],
        r"uniforms\.tex.*image file for tex not found",
        files=project(extra='[uniforms]\ntex = "missing.png"'),
    ),
    Case(
        "project-pass-uniform-sampler-file-missing",
        "project",
        ["render", "p", "-o", "x.png"],
        r"passes\[0\]\.uniforms\.tex.*not found",
        files=project(pass_extra='uniforms = { tex = "gone.png" }'),
    ),
    Case(
        "project-set-cube-npy-not-six-faces",
        "cli",
        ["render", "p", "-o", "x.png", "--set", "env=flat.npy"],
        r"flat\.npy: a cube map from \.npy needs shape \(6, S, S\)",
        files={**project(CUBE_FRAG), "flat.npy": _npy(np.zeros((4, 4, 3), np.float32))},
    ),
    Case(
        "project-set-cube-npy-faces-not-square",
        "cli",
        ["render", "p", "-o", "x.png", "--set", "env=faces.npy"],
        r"needs shape \(6, S, S\).*\(6, 4, 5, 3\)",
        files={**project(CUBE_FRAG), "faces.npy": _npy(np.zeros((6, 4, 5, 3), np.float32))},
    ),
    Case(
        "sampler-file-to-shadow-sampler",
        "api",
        api(lambda: _texture_for_sampler("small.png", "sampler2DShadow")),
        r"cannot feed a uniform of type sampler2DShadow",
        error=UniformError,
        files={"small.png": SMALL_PNG},
    ),
    Case(
        "sampler-png-to-sampler3d",
        "api",
        api(lambda: _texture_for_sampler("small.png", "sampler3D")),
        r"sampler3D uniform takes a \.npy volume",
        files={"small.png": SMALL_PNG},
    ),
    Case(
        "sampler-cube-five-faces",
        "api",
        api(lambda: _texture_for_sampler("faces.npy", "samplerCube")),
        r"\(6, S, S\).*got \(5, 4, 4, 3\)",
        files={"faces.npy": _npy(np.zeros((5, 4, 4, 3), np.float32))},
    ),
    Case(
        "sampler-cube-panorama-bomb",
        "api",
        api(lambda: _texture_for_sampler("bomb.png", "samplerCube")),
        LIMIT,
        files={"bomb.png": BOMB_PNG},
    ),
]

MESH_CASES = [
    Case(
        "mesh-garbage-stl",  # was "No module named 'charset_normalizer'"
        "cli",
        [*MESH_RENDER, "g.stl"],
        r"cannot read mesh file g\.stl as STL: it is neither ASCII STL text nor a binary STL",
        files={**MESH_FILES, "g.stl": GARBAGE},
    ),
    Case(
        "mesh-garbage-obj",
        "cli",
        [*MESH_RENDER, "g.obj"],
        r"cannot read mesh file g\.obj as Wavefront OBJ: it is not UTF-8 text",
        files={**MESH_FILES, "g.obj": GARBAGE},
    ),
    Case(
        "mesh-garbage-off",
        "cli",
        [*MESH_RENDER, "g.off"],
        r"cannot read mesh file g\.off as OFF: it is not UTF-8 text",
        files={**MESH_FILES, "g.off": GARBAGE},
    ),
    Case(
        "mesh-garbage-gltf",
        "cli",
        [*MESH_RENDER, "g.gltf"],
        r"cannot read mesh file g\.gltf as glTF: it is not glTF's JSON text",
        files={**MESH_FILES, "g.gltf": GARBAGE},
    ),
    Case(
        "mesh-empty-obj",
        "cli",
        [*MESH_RENDER, "e.obj"],
        r"e\.obj as Wavefront OBJ: the file is empty \(0 bytes\)",
        files={**MESH_FILES, "e.obj": b""},
    ),
    Case(
        "mesh-empty-ply",
        "cli",
        [*MESH_RENDER, "e.ply"],
        r"e\.ply as PLY: the file is empty",
        files={**MESH_FILES, "e.ply": b""},
    ),
    Case(
        "mesh-empty-glb",
        "cli",
        [*MESH_RENDER, "e.glb"],
        r"e\.glb as binary glTF \(GLB\): the file is empty",
        files={**MESH_FILES, "e.glb": b""},
    ),
    Case(
        "mesh-empty-stl",
        "cli",
        [*MESH_RENDER, "e.stl"],
        r"e\.stl as STL: the file is empty",
        files={**MESH_FILES, "e.stl": b""},
    ),
    Case(
        "mesh-truncated-obj-vertex",
        "cli",
        [*MESH_RENDER, "t.obj"],
        r"t\.obj as Wavefront OBJ: vertices need 3 coordinates each, the file gives 2",
        files={**MESH_FILES, "t.obj": "v 0 0 0\nv 1 0 0\nv 0 1\nf 1 2 3\n"},
    ),
    Case(
        "mesh-truncated-ply",
        "cli",
        [*MESH_RENDER, "t.ply"],
        r"cannot read mesh file t\.ply as PLY: .*truncated or corrupt",
        files={**MESH_FILES, "t.ply": TRUNCATED_PLY},
    ),
    Case(
        "mesh-truncated-glb",
        "cli",
        [*MESH_RENDER, "t.glb"],
        r"cannot read mesh file t\.glb as binary glTF \(GLB\)",
        files={**MESH_FILES, "t.glb": TRUNCATED_GLB},
    ),
    Case(
        "mesh-obj-face-beyond-vertices",
        "cli",
        [*MESH_RENDER, "f.obj"],
        r"cannot read mesh file f\.obj as Wavefront OBJ",
        files={**MESH_FILES, "f.obj": "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n"},
    ),
    Case(
        "mesh-all-nan-coordinates",
        "cli",
        [*MESH_RENDER, "nan.obj"],
        r"nan\.obj: 1 of the 3 vertices have NaN or infinite coordinates.*nothing is left",
        files={**MESH_FILES, "nan.obj": NAN_OBJ},
    ),
    Case(
        "mesh-some-nan-coordinates-warn",
        "api",
        lambda d: _sw().load_mesh("nan2.obj"),
        r"nan2\.obj: 1 vertex\(es\) with NaN or infinite coordinates; the 1 triangle\(s\)",
        files={"nan2.obj": PARTLY_NAN_OBJ},
        warn=True,
    ),
    Case(
        "mesh-folder-bare-name",  # was "unknown built-in mesh 'models'"
        "cli",
        [*MESH_RENDER, "models"],
        r"models is a folder, not a mesh file",
        files=MESH_FILES,
        setup=folder("models"),
    ),
    Case(
        "mesh-folder-with-mesh-suffix",
        "cli",
        [*MESH_RENDER, "scene.obj"],
        r"scene\.obj is a folder, not a mesh file",
        files=MESH_FILES,
        setup=folder("scene.obj"),
    ),
    Case(
        "mesh-fifo",
        "cli",
        [*MESH_RENDER, "pipe.obj"],
        r"pipe\.obj is not a regular file",
        files=MESH_FILES,
        setup=fifo("pipe.obj"),
    ),
    Case(
        "load-mesh-int",
        "api",
        api(lambda: _sw().load_mesh(42)),
        r"a mesh is a built-in name, a file path or a Mesh, not int 42.*sphere",
    ),
    Case(
        "load-mesh-none",
        "api",
        api(lambda: _sw().load_mesh(None)),
        r"a mesh is a built-in name, a file path or a Mesh, not NoneType",
    ),
    Case(
        "load-mesh-bytes",
        "api",
        api(lambda: _sw().load_mesh(b"cube.obj")),
        r"not bytes",
    ),
    Case(
        "load-mesh-empty-string",
        "api",
        api(lambda: _sw().load_mesh("")),
        r"an empty string is not a mesh",
    ),
    Case(
        "load-mesh-folder-path",
        "api",
        lambda d: _sw().load_mesh(d / "models"),
        r"models is a folder, not a mesh file",
        setup=folder("models"),
    ),
    Case(
        "render-mesh-int",
        "api",
        api(lambda: _sw().render(VERT, FRAG, size=(4, 4), mesh=3.5)),
        r"not float 3\.5",
    ),
    Case(
        "project-pass-garbage-stl",
        "project",
        ["render", "p", "-o", "x.png"],
        r"cannot read mesh file .*g\.stl as STL",
        files={
            "p/shaderworks.toml": '[project]\nsize = [8, 8]\n[[passes]]\nvertex = "v.vert"\n'
            'fragment = "f.frag"\nmesh = "g.stl"\n',
            "p/v.vert": VERT,
            "p/f.frag": FRAG,
            "p/g.stl": GARBAGE,
        },
    ),
]

SHADER_CASES = [
    Case(
        "fragment-file-empty",  # was a driver error without the file's name
        "cli",
        ["render", "--fragment", "empty.frag", "-o", "x.png"],
        r"fragment shader file empty\.frag is empty",
        files={"empty.frag": ""},
    ),
    Case(
        "vertex-file-only-white-space",
        "cli",
        ["render", "--vertex", "ws.vert", "--fragment", "f.frag", "-o", "x.png"],
        r"vertex shader file ws\.vert is empty \(only white space\)",
        files={"ws.vert": "  \n\n\t\n", "f.frag": FRAG},
    ),
    Case(
        "geometry-file-empty",
        "cli",
        ["render", "--geometry", "e.geom", "--fragment", "f.frag", "-o", "x.png"],
        r"geometry shader file e\.geom is empty",
        files={"e.geom": "", "f.frag": FRAG},
    ),
    Case(
        "combined-shader-file-empty",
        "cli",
        ["render", "--shader", "all.glsl", "-o", "x.png"],
        r"all\.glsl is empty",
        files={"all.glsl": "\n"},
    ),
    Case(
        "fragment-dev-zero",  # was "file not found"; reading it would never end
        "cli",
        ["render", "--fragment", "/dev/zero", "-o", "x.png"],
        r"fragment shader file /dev/zero is a device, not a regular file",
    ),
    Case(
        "fragment-fifo",  # was "file not found"; reading it would block for ever
        "cli",
        ["render", "--fragment", "pipe.frag", "-o", "x.png"],
        r"pipe\.frag is a named pipe \(FIFO\), not a regular file",
        setup=fifo("pipe.frag"),
    ),
    Case(
        "vertex-fifo",
        "cli",
        ["check", "--vertex", "pipe.vert", "--fragment", "f.frag"],
        r"vertex shader file pipe\.vert is a named pipe",
        files={"f.frag": FRAG},
        setup=fifo("pipe.vert"),
    ),
    Case(
        "fragment-binary-file",
        "cli",
        ["render", "--fragment", "blob.frag", "-o", "x.png"],
        r"blob\.frag is a binary file, not GLSL text \(a NUL byte at offset 4\)",
        files={"blob.frag": b"void\0main"},
    ),
    Case(
        "fragment-not-utf8",
        "cli",
        ["render", "--fragment", "latin.frag", "-o", "x.png"],
        r"latin\.frag is not UTF-8 text \(invalid continuation byte at byte 22\)",
        files={"latin.frag": FRAG.encode()[:20] + b"//\xe9t\xe9\n" + FRAG.encode()[20:]},
    ),
    Case(
        "shader-file-over-size-limit",
        "cli",
        ["render", "--fragment", "f.frag", "-o", "x.png"],
        r"f\.frag is \d+ bytes, more than the 100 a shader file may have.*"
        r"SHADERWORKS_MAX_SHADER_FILE_BYTES",
        files={"f.frag": FRAG + "// padding\n" * 10},
    ),
    Case(
        "api-fragment-empty-string",
        "api",
        api(lambda: _sw().render(fragment="", size=(4, 4))),
        r"the fragment shader is an empty string",
    ),
    Case(
        "api-fragment-fifo",
        "api",
        lambda d: _sw().render(fragment=d / "pipe.frag", size=(4, 4)),
        r"named pipe",
        setup=fifo("pipe.frag"),
    ),
    Case(
        "project-pass-fragment-empty",
        "project",
        ["render", "p", "-o", "x.png"],
        r"s\.frag is empty",
        files=project(""),
    ),
    Case(
        "project-pass-fragment-binary",
        "project",
        ["render", "p", "-o", "x.png"],
        r"s\.frag is a binary file",
        files=project("\0\0\0\0"),
    ),
]

PROJECT_PATH_CASES = [
    Case(
        "render-frag-as-project",  # was a TOML syntax error
        "cli",
        ["render", "f.frag", "-o", "x.png"],
        r"f\.frag: is a shader file, not a project.*render --fragment f\.frag",
        files={"f.frag": FRAG},
    ),
    Case(
        "check-frag-as-project",
        "cli",
        ["check", "f.frag"],
        r"is a shader file, not a project.*--fragment",
        files={"f.frag": FRAG},
    ),
    Case(
        "render-vert-as-project",
        "cli",
        ["render", "v.vert", "-o", "x.png"],
        r"is a shader file, not a project.*render --vertex v\.vert",
        files={"v.vert": VERT},
    ),
    Case(
        "render-glsl-as-project",
        "cli",
        ["render", "all.glsl", "-o", "x.png"],
        r"is a shader file, not a project.*render --shader all\.glsl",
        files={"all.glsl": "a = 1\n"},  # parses as TOML, is still no project
    ),
    Case(
        "render-project-api-frag",
        "api",
        api(lambda: _sw().render_project("f.frag")),
        r"is a shader file, not a project.*sw\.render\(fragment='f\.frag'\)",
        files={"f.frag": FRAG},
    ),
    Case(
        "render-binary-file-as-project",
        "cli",
        ["render", "blob.bin", "-o", "x.png"],
        r"blob\.bin: is not a project file \(it is a binary file\)",
        files={"blob.bin": b"\0\1\2" + GARBAGE},
    ),
    Case(
        "render-png-as-project",
        "cli",
        ["render", "small.png", "-o", "x.png"],
        r"small\.png: is not a project file",
        files={"small.png": SMALL_PNG},
    ),
    Case(
        "render-text-file-as-project",
        "cli",
        ["render", "notes.txt", "-o", "x.png"],
        r"notes\.txt: is not a project file \(it is not TOML\)",
        files={"notes.txt": "remember to render the brick shader\n"},
    ),
    Case(
        "render-non-utf8-file-as-project",
        "cli",
        ["render", "notes.txt", "-o", "x.png"],
        r"notes\.txt: is not a project file \(it is not UTF-8 text\)",
        files={"notes.txt": b"caf\xe9\n"},
    ),
    Case(
        "render-missing-project-folder",
        "cli",
        ["render", "nowhere", "-o", "x.png"],
        r"nowhere: project folder or file not found",
    ),
    Case(
        "render-folder-of-shaders-as-project",
        "cli",
        ["render", "shaders", "-o", "x.png"],
        r"no shaderworks\.toml in this folder.*render --fragment shaders/a\.frag",
        files={"shaders/a.frag": FRAG},
    ),
    Case(
        "render-fifo-as-project",
        "cli",
        ["render", "pipe.toml", "-o", "x.png"],
        r"pipe\.toml: is not a regular file",
        setup=fifo("pipe.toml"),
    ),
    Case(
        "render-dev-zero-as-project",
        "cli",
        ["render", "/dev/zero", "-o", "x.png"],
        r"/dev/zero: is not a regular file",
    ),
    Case(
        "project-vertex-count-huge",  # allocated a 44 GiB dummy array
        "project",
        ["render", "p", "-o", "x.png"],
        r"passes\[0\]\.vertex_count: 2000000000 is out of range; accepted: 1\.\.1048576",
        files={
            "p/shaderworks.toml": '[project]\nsize = [8, 8]\n[[passes]]\nvertex = "v.vert"\n'
            'fragment = "f.frag"\nmesh = "none"\nvertex_count = 2000000000\nprimitive = "points"\n',
            "p/v.vert": ATTRIBUTELESS_VERT,
            "p/f.frag": FRAG,
        },
    ),
    Case(
        "api-render-project-vertex-count-over-limit",
        "api",
        api(lambda: _sw().render_project("p")),
        r"vertex_count: 1048577 is out of range",
        files={
            "p/shaderworks.toml": '[project]\nsize = [8, 8]\n[[passes]]\nvertex = "v.vert"\n'
            'fragment = "f.frag"\nmesh = "none"\nvertex_count = 1048577\nprimitive = "points"\n',
            "p/v.vert": ATTRIBUTELESS_VERT,
            "p/f.frag": FRAG,
        },
    ),
]

CASES = [*IMAGE_CASES, *SAMPLER_CASES, *MESH_CASES, *SHADER_CASES, *PROJECT_PATH_CASES]


@parametrize(CASES)
def test_bad_input_file(
    case: Case, tmp_path: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    for name, value in CASE_ENV.get(case.id, {}).items():
        monkeypatch.setenv(name, value)
    check_case(case, tmp_path, capsys)


def test_every_env_row_exists() -> None:
    assert set(CASE_ENV) <= {c.id for c in CASES}


# -- what the fixed loaders give (numbers read back from GL) --------------------------------


def _render_sampling(frag: str, uniforms: dict, size: tuple[int, int] = (4, 4)) -> np.ndarray:
    import shaderworks as sw

    return np.asarray(sw.render(fragment=frag, size=size, uniforms=uniforms))


@pytest.mark.parametrize(
    ("mode", "array", "grey", "alpha"),
    [
        ("L", np.full((4, 4), 51, np.uint8), 0.2, 1.0),
        (
            "LA",
            GREY_ALPHA,
            0.4,
            0.6,
        ),
        (None, np.full((4, 4), 65535 // 5, np.uint16), 0.2, 1.0),  # 16-bit grey (I;16)
    ],
)
def test_grey_png_samples_as_grey(
    tmp_path: Path, gl: Any, mode: str | None, array: np.ndarray, grey: float, alpha: float
) -> None:
    Image.fromarray(array, mode).save(tmp_path / "grey.png")
    pixel = _render_sampling(TEX_FRAG, {"tex": str(tmp_path / "grey.png")})[2, 2]
    assert pixel[0] == pixel[1] == pixel[2], f"grey sampled as {pixel}"
    np.testing.assert_allclose(pixel, [grey, grey, grey, alpha], atol=1.5 / 255)


def test_grey_texture_in_a_project_samples_as_grey(tmp_path: Path, gl: Any) -> None:
    from shaderworks.project.runner import render_project

    for name, text in project(extra='[textures.img]\nfile = "g.png"', pass_extra=BIND_IMG).items():
        (tmp_path / name).parent.mkdir(parents=True, exist_ok=True)
        (tmp_path / name).write_text(text)
    Image.fromarray(np.full((4, 4), 128, np.uint8), "L").save(tmp_path / "p/g.png")
    pixel = np.asarray(render_project(tmp_path / "p"))[4, 4]
    np.testing.assert_allclose(pixel, [128 / 255] * 3 + [1.0], atol=1e-3)


def _cube_probe(directions: list[tuple[float, float, float]]) -> str:
    """A fragment shader whose pixel column i samples ``env`` in direction i."""
    cases = "".join(
        f"    if (i == {i}) d = vec3({x:.1f}, {y:.1f}, {z:.1f});\n"
        for i, (x, y, z) in enumerate(directions)
    )
    return (
        "#version 330\nuniform samplerCube env;\nout vec4 color;\nvoid main() {\n"
        "    int i = int(gl_FragCoord.x);\n    vec3 d = vec3(0.0, 0.0, 1.0);\n"
        f"{cases}    color = texture(env, d);\n}}\n"
    )


AXES = [(1, 0, 0), (-1, 0, 0), (0, 1, 0), (0, -1, 0), (0, 0, 1), (0, 0, -1)]


def test_panorama_file_to_sampler_cube_is_a_cube_map(tmp_path: Path, gl: Any) -> None:
    import shaderworks as sw

    (tmp_path / "pano.png").write_bytes(PANORAMA_PNG)
    texture = _texture_for_sampler(str(tmp_path / "pano.png"), "samplerCube")
    assert type(texture).__name__ == "TextureCube"
    image = np.asarray(
        sw.render(fragment=_cube_probe(AXES), size=(6, 1), uniforms={"env": texture})
    )[0]
    np.testing.assert_allclose(image[2], [1, 0, 0, 1], atol=1e-3)  # up: the red sky
    np.testing.assert_allclose(image[3], [0, 0, 1, 1], atol=1e-3)  # down: the blue ground
    # cached until the file changes: one texture object for the same file and options
    assert _texture_for_sampler(str(tmp_path / "pano.png"), "samplerCube") is texture


def test_six_face_npy_to_sampler_cube_keeps_gl_face_order(tmp_path: Path, gl: Any) -> None:
    import shaderworks as sw

    colours = np.array(
        [[1, 0, 0], [0, 1, 0], [0, 0, 1], [1, 1, 0], [0, 1, 1], [1, 0, 1]], np.float32
    )
    faces = np.broadcast_to(colours[:, None, None, :], (6, 4, 4, 3)).copy()
    np.save(tmp_path / "faces.npy", faces)
    texture = _texture_for_sampler(str(tmp_path / "faces.npy"), "samplerCube")
    image = np.asarray(
        sw.render(fragment=_cube_probe(AXES), size=(6, 1), uniforms={"env": texture})
    )[0]
    np.testing.assert_allclose(image[:, :3], colours, atol=1e-4)


def test_project_sampler_cube_uniform_from_panorama(tmp_path: Path, gl: Any) -> None:
    from shaderworks.project.runner import ProjectRunner

    files = project(_cube_probe(AXES), extra='[uniforms]\nenv = "pano.png"')
    files["p/shaderworks.toml"] = files["p/shaderworks.toml"].replace("[8, 8]", "[6, 1]")
    for name, text in files.items():
        (tmp_path / name).parent.mkdir(parents=True, exist_ok=True)
        (tmp_path / name).write_text(text)
    (tmp_path / "p/pano.png").write_bytes(PANORAMA_PNG)
    image = np.asarray(ProjectRunner.open(tmp_path / "p").render_frame())[0]
    np.testing.assert_allclose(image[2], [1, 0, 0, 1], atol=1e-3)
    np.testing.assert_allclose(image[3], [0, 0, 1, 1], atol=1e-3)


def test_project_set_sampler_overrides_inputs_and_loads_a_volume(tmp_path: Path, gl: Any) -> None:
    from shaderworks.project.runner import ProjectRunner

    files = project(VOLUME_FRAG)
    for name, text in files.items():
        (tmp_path / name).parent.mkdir(parents=True, exist_ok=True)
        (tmp_path / name).write_text(text)
    volume = np.zeros((2, 2, 2, 3), np.float32)
    volume[..., 1] = 0.75  # green everywhere
    np.save(tmp_path / "vol.npy", volume)
    runner = ProjectRunner.open(tmp_path / "p", uniforms={"vol": str(tmp_path / "vol.npy")})
    np.testing.assert_allclose(np.asarray(runner.render_frame())[4, 4], [0, 0.75, 0, 1], atol=1e-5)

    # --set beats the pass's own inputs (the command line wins)
    (tmp_path / "red.png").write_bytes(_png(np.full((2, 2, 3), (255, 0, 0), np.uint8)))
    (tmp_path / "p/blue.png").write_bytes(_png(np.full((2, 2, 3), (0, 0, 255), np.uint8)))
    toml = tmp_path / "p/shaderworks.toml"
    toml.write_text(toml.read_text().replace('"s.frag"\n', '"s.frag"\ninputs = { tex = "img" }\n'))
    toml.write_text(toml.read_text() + '[textures.img]\nfile = "blue.png"\n')
    (tmp_path / "p/s.frag").write_text(TEX_FRAG)
    plain = ProjectRunner.open(tmp_path / "p").render_frame()
    np.testing.assert_allclose(np.asarray(plain)[4, 4], [0, 0, 1, 1], atol=1e-5)
    overridden = ProjectRunner.open(tmp_path / "p", uniforms={"tex": str(tmp_path / "red.png")})
    np.testing.assert_allclose(np.asarray(overridden.render_frame())[4, 4], [1, 0, 0, 1], atol=1e-5)


def test_cube_face_over_the_driver_limit_is_refused(
    tmp_path: Path, gl: Any, monkeypatch: pytest.MonkeyPatch
) -> None:
    from shaderworks.gl import textures

    real = textures.texture_size_limit
    monkeypatch.setattr(
        textures,
        "texture_size_limit",
        lambda name: 4 if name == "GL_MAX_CUBE_MAP_TEXTURE_SIZE" else real(name),
    )
    with pytest.raises(InputError, match=r"cube-map face is 8x8 texels.*CUBE_MAP_TEXTURE_SIZE = 4"):
        textures.texture_cube([np.zeros((8, 8, 3), np.float32)] * 6, place="env")
    textures.texture_cube([np.zeros((4, 4, 3), np.float32)] * 6, place="env")  # at the limit


def test_texture_at_the_driver_limit_is_made(gl: Any) -> None:
    from shaderworks.gl.textures import texture_2d, texture_size_limit

    limit = texture_size_limit("GL_MAX_TEXTURE_SIZE")
    assert limit is not None and limit >= 1024
    texture = texture_2d(np.zeros((1, limit, 1), np.float32))
    assert texture.size == (limit, 1)
    texture.release()


def test_image_limit_raised_by_the_environment(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    from shaderworks.io.images import load_texture_image

    (tmp_path / "big.png").write_bytes(NEAR_BOMB_PNG)
    (tmp_path / "small.png").write_bytes(SMALL_PNG)
    before = Image.MAX_IMAGE_PIXELS
    with pytest.raises(InputError, match="limit of 89,478,485"):
        load_texture_image(tmp_path / "big.png")
    monkeypatch.setenv("SHADERWORKS_MAX_IMAGE_PIXELS", "none")
    # past the size check, the (missing) pixel data is what fails now
    with pytest.raises(InputError, match="cannot read as an image: image file is truncated"):
        load_texture_image(tmp_path / "big.png")
    monkeypatch.setenv("SHADERWORKS_MAX_IMAGE_PIXELS", "16")
    assert load_texture_image(tmp_path / "small.png").shape == (4, 4, 3)  # exactly at it
    assert before == Image.MAX_IMAGE_PIXELS  # Pillow's own setting is left as it was


def test_shader_file_at_the_size_limit_is_read(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    from shaderworks.glsl.source import load_source

    (tmp_path / "f.frag").write_text(FRAG)
    monkeypatch.setenv("SHADERWORKS_MAX_SHADER_FILE_BYTES", str(len(FRAG)))
    assert load_source(tmp_path / "f.frag").text == FRAG
    bom = tmp_path / "bom.frag"
    bom.write_bytes(b"\xef\xbb\xbf" + FRAG.encode())
    monkeypatch.delenv("SHADERWORKS_MAX_SHADER_FILE_BYTES")
    assert load_source(bom).text == FRAG  # a BOM from a Windows editor is dropped
