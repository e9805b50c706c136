"""Bad texture inputs (issue 11, part 5): exit 2 with a message that names the fault.

Sampler options that are not options, files that are not pictures, folders that are not
cube maps, through the CLI (``--set``), the API (``uniforms=``) and a project's uniforms.
"""

from __future__ import annotations

import io
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from badinput import Case, check_case, parametrize
from shaderworks.errors import InputError, UniformError

TEX_FRAG = (
    "#version 330\nuniform sampler2D tex;\nin vec2 uv;\nout vec4 color;\n"
    "void main() { color = texture(tex, uv); }\n"
)
CUBE_FRAG = (
    "#version 330\nuniform samplerCube env;\nin vec2 uv;\nout vec4 color;\n"
    "void main() { color = texture(env, vec3(uv * 2.0 - 1.0, 1.0)); }\n"
)
RENDER = ["render", "--fragment", "s.frag", "-o", "x.png"]


def _png(size: tuple[int, int] = (2, 2)) -> bytes:
    buffer = io.BytesIO()
    Image.fromarray(np.zeros((size[1], size[0], 3), dtype=np.uint8), "RGB").save(buffer, "PNG")
    return buffer.getvalue()


PNG = _png()
FACES = ("px", "nx", "py", "ny", "pz", "nz")


def _render(uniforms: dict[str, object], fragment: str = TEX_FRAG):
    import shaderworks as sw

    return lambda folder: sw.render(fragment=fragment, size=(2, 2), uniforms=uniforms)


CASES = [
    Case(
        "option-unknown",
        "cli",
        [*RENDER, "--set", "tex=t.png:wrp=clamp"],
        r"unknown sampler option 'wrp'.*accepted: wrap=repeat\|clamp\|mirror.*did you mean 'wrap'",
        files={"s.frag": TEX_FRAG, "t.png": PNG},
    ),
    Case(
        "option-without-its-value",
        "cli",
        [*RENDER, "--set", "tex=t.png:wrap"],
        r"sampler option 'wrap' in 't\.png:wrap' needs a value: wrap=repeat\|clamp\|mirror",
        files={"s.frag": TEX_FRAG, "t.png": PNG},
    ),
    Case(
        "option-bad-wrap",
        "cli",
        [*RENDER, "--set", "tex=t.png:wrap=repaet"],
        r"wrap='repaet' is not a wrap setting.*repeat, clamp, mirror.*did you mean 'repeat'",
        files={"s.frag": TEX_FRAG, "t.png": PNG},
    ),
    Case(
        "option-bad-filter",
        "cli",
        [*RENDER, "--set", "tex=t.png:filter=cubic"],
        r"filter='cubic' is not a filter setting.*linear, nearest",
        files={"s.frag": TEX_FRAG, "t.png": PNG},
    ),
    Case(
        "option-bare-word",
        "cli",
        [*RENDER, "--set", "tex=t.png:neerest"],
        r"unknown sampler option 'neerest'.*did you mean 'nearest'",
        files={"s.frag": TEX_FRAG, "t.png": PNG},
    ),
    Case(
        "option-twice",
        "cli",
        [*RENDER, "--set", "tex=t.png:wrap=clamp,wrap=repeat"],
        r"wrap is given twice \(clamp and repeat\)",
        files={"s.frag": TEX_FRAG, "t.png": PNG},
    ),
    Case(
        "option-empty-item",
        "cli",
        [*RENDER, "--set", "tex=t.png:clamp,,mipmap"],
        r"empty sampler option",
        files={"s.frag": TEX_FRAG, "t.png": PNG},
    ),
    Case(
        "option-no-file",
        "cli",
        [*RENDER, "--set", "tex=:clamp"],
        r"no file before the sampler options",
        files={"s.frag": TEX_FRAG},
    ),
    Case(
        "option-missing-file",
        "cli",
        [*RENDER, "--set", "tex=nope.png:clamp"],
        r"image file for tex not found: '.*nope\.png'",
        files={"s.frag": TEX_FRAG},
    ),
    Case(
        "option-api",
        "api",
        _render({"tex": "t.png:wrap=sideways"}),
        r"wrap='sideways' is not a wrap setting",
        error=UniformError,
        files={"t.png": PNG},
    ),
    Case(
        "unreadable-png",
        "cli",
        [*RENDER, "--set", "tex=t.png"],
        r"t\.png: cannot read as an image",
        files={"s.frag": TEX_FRAG, "t.png": b"not a picture at all"},
    ),
    Case(
        "truncated-hdr",
        "cli",
        [*RENDER, "--set", "tex=t.hdr"],
        r"t\.hdr: cannot read as a Radiance HDR file: the file ends in scanline 0 of 4",
        files={
            "s.frag": TEX_FRAG,
            "t.hdr": b"#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 4 +X 4\n\x01\x02",
        },
    ),
    Case(
        "not-hdr",
        "cli",
        [*RENDER, "--set", "tex=t.hdr"],
        r"t\.hdr: cannot read as a Radiance HDR file: it does not start with #\?RADIANCE",
        files={"s.frag": TEX_FRAG, "t.hdr": PNG},
    ),
    Case(
        "xyze-hdr",
        "cli",
        [*RENDER, "--set", "tex=t.hdr"],
        r"FORMAT=32-bit_rle_xyze is not RGBE",
        files={"s.frag": TEX_FRAG, "t.hdr": b"#?RADIANCE\nFORMAT=32-bit_rle_xyze\n\n-Y 1 +X 1\n"},
    ),
    Case(
        "truncated-png16",
        "cli",
        [*RENDER, "--set", "tex=t.png"],
        r"t\.png: cannot read as an image",
        setup=lambda d: _truncated_png16(d / "t.png"),
        files={"s.frag": TEX_FRAG},
    ),
    Case(
        "cube-folder-missing-faces",
        "cli",
        [*RENDER, "--set", "env=sky"],
        r"does not hold six cube-map faces: faces ny, pz, nz are missing.*px\.png, nx\.png",
        files={"s.frag": CUBE_FRAG, **{f"sky/{w}.png": PNG for w in FACES[:3]}},
    ),
    Case(
        "cube-folder-empty",
        "cli",
        [*RENDER, "--set", "env=sky"],
        r"not a cube-map folder.*no image files in it",
        setup=lambda d: (d / "sky").mkdir(),
        files={"s.frag": CUBE_FRAG},
    ),
    Case(
        "cube-folder-two-files-a-face",
        "cli",
        [*RENDER, "--set", "env=sky"],
        r"two files name the cube face 'px': px\.jpg, px\.png",
        files={
            "s.frag": CUBE_FRAG,
            **{f"sky/{w}.png": PNG for w in FACES},
            "sky/px.jpg": PNG,
        },
    ),
    Case(
        "cube-folder-faces-differ",
        "cli",
        [*RENDER, "--set", "env=sky"],
        r"cube faces must be square and all of one size: px\.png is 2x2, pz\.png is 4x4",
        files={
            "s.frag": CUBE_FRAG,
            **{f"sky/{w}.png": PNG for w in FACES},
            "sky/pz.png": _png((4, 4)),
        },
    ),
    Case(
        "cube-folder-api",
        "api",
        _render({"env": "sky"}, CUBE_FRAG),
        r"faces .* are missing",
        error=InputError,
        files={"sky/px.png": PNG},
    ),
    Case(
        "folder-to-sampler2d",
        "cli",
        [*RENDER, "--set", "tex=sky"],
        r"sky is not a regular file \(a folder\)",
        files={"s.frag": TEX_FRAG, **{f"sky/{w}.png": PNG for w in FACES}},
    ),
    Case(
        "option-wrap-for-cube",
        "cli",
        [*RENDER, "--set", "env=sky:wrap=clamp"],
        r"env is a samplerCube: wrap=clamp does nothing for a samplerCube.*filter= and mipmap",
        files={"s.frag": CUBE_FRAG, **{f"sky/{w}.png": PNG for w in FACES}},
    ),
    Case(
        "option-flip-for-cube",
        "cli",
        [*RENDER, "--set", "env=pano.png:flip=y"],
        r"flip=y does nothing for a samplerCube",
        files={"s.frag": CUBE_FRAG, "pano.png": _png((8, 4))},
    ),
    Case(
        "project-uniform-option",
        "project",
        ["render", "p", "-o", "x.png"],
        r"uniforms\.tex.*unknown sampler option 'wrapp'",
        files={
            "p/shaderworks.toml": '[[passes]]\nfragment = "s.frag"\n[uniforms]\n'
            'tex = "t.png:wrapp=clamp"\n',
            "p/s.frag": TEX_FRAG,
            "p/t.png": PNG,
        },
    ),
]


def _truncated_png16(path: Path) -> None:
    import struct
    import zlib

    def chunk(kind: bytes, body: bytes) -> bytes:
        crc = zlib.crc32(kind + body) & 0xFFFFFFFF
        return struct.pack(">I", len(body)) + kind + body + struct.pack(">I", crc)

    rows = zlib.compress(b"\x00" + bytes(12))  # one row of 2 RGB16 pixels; the header says 8
    header = struct.pack(">IIBBBBB", 2, 8, 16, 2, 0, 0, 0)
    path.write_bytes(
        b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", header) + chunk(b"IDAT", rows) + chunk(b"IEND", b"")
    )


@parametrize(CASES)
def test_bad_texture(case: Case, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    check_case(case, tmp_path, capsys)


def test_windows_drive_letters_are_paths_not_options() -> None:
    from shaderworks.uniform_values import SamplerOptions, split_sampler_value

    for text in (r"C:\textures\bricks.png", "C:/textures/bricks.png", "a:b.png"):
        assert split_sampler_value(text) == (text, SamplerOptions())
    assert split_sampler_value(r"C:\t\b.png:wrap=clamp,nearest") == (
        r"C:\t\b.png",
        SamplerOptions(wrap="clamp", filter="nearest"),
    )
