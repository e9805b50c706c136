"""Texture inputs as people have them (issue 11, part 5), sampled by real shaders.

Every file is written here (Pillow, OpenEXR, or a few lines of PNG / Radiance encoder of
the test's own), given to a sampler uniform, sampled by a fragment shader into a float
target and compared with the pixels the test wrote. Cube maps are checked against a NumPy
version of the GL cube-map face table, panoramas against the documented mapping, each
sampler option by a pixel that differs between its settings.
"""

from __future__ import annotations

import struct
import subprocess
import sys
import zlib
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

import shaderworks as sw
from shaderworks.gallery import examples_root

RNG = np.random.default_rng(11)

# Samples texel (x, y) of a W x H texture at pixel (x, y) of a W x H render: its centre.
SAMPLE_2D = """#version 330 core
uniform sampler2D tex;
out vec4 color;
void main() { color = texture(tex, gl_FragCoord.xy / vec2(textureSize(tex, 0))); }
"""


def sample(value: object, size: tuple[int, int]) -> np.ndarray:
    """The render (row 0 at the top) of SAMPLE_2D with ``tex`` = ``value``."""
    return sw.render(fragment=SAMPLE_2D, size=size, uniforms={"tex": value})


def rgba(data: np.ndarray) -> np.ndarray:
    """What a shader samples from (H, W, C) picture values: grey to RGB, alpha 1."""
    if data.ndim == 2:
        data = data[:, :, None]
    channels = data.shape[2]
    if channels in (1, 2):
        data = np.concatenate([np.repeat(data[:, :, :1], 3, axis=2), data[:, :, 1:]], axis=2)
    if data.shape[2] == 3:
        data = np.concatenate([data, np.ones_like(data[:, :, :1])], axis=2)
    return data.astype(np.float32)


# -- files of every kind ------------------------------------------------------------------


def test_8bit_rgb_and_rgba_png(tmp_path: Path, gl) -> None:
    for mode, channels in (("RGB", 3), ("RGBA", 4)):
        data = RNG.integers(0, 256, (3, 5, channels), dtype=np.uint8)
        Image.fromarray(data, mode).save(tmp_path / f"{mode}.png")
        got = sample(str(tmp_path / f"{mode}.png"), (5, 3))
        np.testing.assert_allclose(got, rgba(data / 255.0), atol=1e-6)


def test_greyscale_samples_as_grey_in_rgb_with_alpha_one(tmp_path: Path, gl) -> None:
    grey = RNG.integers(0, 256, (4, 6), dtype=np.uint8)
    Image.fromarray(grey, "L").save(tmp_path / "l.png")
    got = sample(str(tmp_path / "l.png"), (6, 4))
    np.testing.assert_allclose(got, rgba(grey / 255.0), atol=1e-6)  # (g, g, g, 1)
    alpha = RNG.integers(0, 256, (4, 6), dtype=np.uint8)
    Image.fromarray(np.stack([grey, alpha], axis=-1), "LA").save(tmp_path / "la.png")
    got = sample(str(tmp_path / "la.png"), (6, 4))
    np.testing.assert_allclose(got, rgba(np.stack([grey, alpha], -1) / 255.0), atol=1e-6)


def test_palette_png_with_transparency(tmp_path: Path, gl) -> None:
    palette = np.array([[255, 0, 0], [0, 255, 0], [0, 0, 255], [10, 20, 30]], dtype=np.uint8)
    alpha = np.array([255, 128, 0, 255], dtype=np.uint8)
    index = np.array([[0, 1, 2], [3, 2, 1]], dtype=np.uint8)
    image = Image.fromarray(index, "P")
    image.putpalette(palette.flatten().tolist())
    image.save(tmp_path / "p.png", transparency=alpha.tobytes())
    got = sample(str(tmp_path / "p.png"), (3, 2))
    expected = np.concatenate([palette[index], alpha[index][:, :, None]], axis=2) / 255.0
    np.testing.assert_allclose(got, expected, atol=1e-6)


def test_16bit_greyscale_png(tmp_path: Path, gl) -> None:
    grey = RNG.integers(0, 65536, (3, 4), dtype=np.uint16)
    Image.fromarray(grey).save(tmp_path / "g16.png")  # Pillow writes mode I;16
    got = sample(str(tmp_path / "g16.png"), (4, 3))
    np.testing.assert_allclose(got, rgba(grey / 65535.0), atol=1e-6)


def _paeth(a: int, b: int, c: int) -> int:
    p = a + b - c
    pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
    return a if pa <= pb and pa <= pc else b if pb <= pc else c


def write_png16(path: Path, data: np.ndarray) -> None:
    """A 16-bit PNG (grey-alpha, RGB or RGBA) whose rows use all five filters in turn."""
    height, width, channels = data.shape
    color_type = {2: 4, 3: 2, 4: 6}[channels]
    bpp = 2 * channels
    rows = data.astype(">u2").reshape(height, width * bpp // 2).view(np.uint8)
    out = bytearray()
    previous = np.zeros(width * bpp, dtype=np.int64)
    for y in range(height):
        row = rows[y].astype(np.int64)
        kind = y % 5
        left = np.concatenate([np.zeros(bpp, np.int64), row[:-bpp]])
        upper_left = np.concatenate([np.zeros(bpp, np.int64), previous[:-bpp]])
        if kind == 0:
            filtered = row
        elif kind == 1:
            filtered = row - left
        elif kind == 2:
            filtered = row - previous
        elif kind == 3:
            filtered = row - (left + previous) // 2
        else:
            predicted = [
                _paeth(int(a), int(b), int(c))
                for a, b, c in zip(left, previous, upper_left, strict=True)
            ]
            filtered = row - np.array(predicted, dtype=np.int64)
        out.append(kind)
        out += (filtered % 256).astype(np.uint8).tobytes()
        previous = row

    def chunk(kind: bytes, body: bytes) -> bytes:
        crc = zlib.crc32(kind + body) & 0xFFFFFFFF
        return struct.pack(">I", len(body)) + kind + body + struct.pack(">I", crc)

    header = struct.pack(">IIBBBBB", width, height, 16, color_type, 0, 0, 0)
    path.write_bytes(
        b"\x89PNG\r\n\x1a\n"
        + chunk(b"IHDR", header)
        + chunk(b"IDAT", zlib.compress(bytes(out)))
        + chunk(b"IEND", b"")
    )


@pytest.mark.parametrize("channels", [2, 3, 4])
def test_16bit_colour_png_keeps_all_16_bits(tmp_path: Path, gl, channels: int) -> None:
    data = RNG.integers(0, 65536, (7, 9, channels), dtype=np.uint16)
    write_png16(tmp_path / "c16.png", data)
    got = sample(str(tmp_path / "c16.png"), (9, 7))
    expected = rgba(data / 65535.0)
    np.testing.assert_allclose(got, expected, atol=1e-6)
    # Pillow alone keeps the high byte: the test must tell the two apart
    eight_bit = rgba((data >> 8) / 255.0)
    assert np.abs(eight_bit - expected).max() > 1e-3


def test_jpeg(tmp_path: Path, gl) -> None:
    # flat 8x8 blocks: JPEG at quality 100 without chroma subsampling keeps them nearly exact
    colours = RNG.integers(0, 256, (2, 3, 3), dtype=np.uint8)
    data = np.repeat(np.repeat(colours, 8, axis=0), 8, axis=1)
    Image.fromarray(data, "RGB").save(tmp_path / "j.jpg", quality=100, subsampling=0)
    got = sample(str(tmp_path / "j.jpg"), (24, 16))
    np.testing.assert_allclose(got, rgba(data / 255.0), atol=3 / 255)


def _rgbe(values: np.ndarray) -> np.ndarray:
    """Float RGB -> RGBE bytes (mantissas exact for values the tests choose)."""
    brightest = values.max(axis=-1)
    mantissa, exponent = np.frexp(brightest)
    scale = np.where(brightest > 0, 256.0 / np.exp2(exponent), 0.0)
    out = np.zeros((*values.shape[:2], 4), dtype=np.uint8)
    out[..., :3] = np.floor(values * scale[..., None])
    out[..., 3] = np.where(brightest > 0, exponent + 128, 0)
    return out


def write_hdr(path: Path, values: np.ndarray, *, rle: bool) -> None:
    """A Radiance .hdr file, flat or with run-length encoded scanlines."""
    height, width = values.shape[:2]
    rgbe = _rgbe(values)
    body = bytearray()
    for y in range(height):
        if not rle:
            body += rgbe[y].tobytes()
            continue
        body += bytes([2, 2, width >> 8, width & 255])
        for channel in range(4):
            line = rgbe[y, :, channel]
            x = 0
            while x < width:
                run = 1
                while x + run < width and run < 127 and line[x + run] == line[x]:
                    run += 1
                if run >= 3:
                    body += bytes([128 + run, int(line[x])])
                    x += run
                else:
                    literal = min(width - x, 128)
                    body += bytes([literal]) + line[x : x + literal].tobytes()
                    x += literal
    head = f"#?RADIANCE\nFORMAT=32-bit_rle_rgbe\nEXPOSURE=1.0\n\n-Y {height} +X {width}\n"
    path.write_bytes(head.encode() + bytes(body))


@pytest.mark.parametrize("rle", [False, True])
def test_radiance_hdr(tmp_path: Path, gl, rle: bool) -> None:
    # m * 2**k with m < 256 are exact in RGBE when they share the pixel's exponent (m a
    # multiple of 4, so that m / 2 and m / 4 are whole too)
    values = np.zeros((4, 10, 3))
    values[..., 0] = RNG.integers(32, 64, (4, 10)) * 4 * 2.0 ** RNG.integers(-6, 6, (4, 10))
    values[..., 1] = values[..., 0] / 2
    values[..., 2] = values[..., 0] / 4
    values[1, 3:9] = 3.0  # a run, for the run-length encoder
    write_hdr(tmp_path / "x.hdr", values, rle=rle)
    got = sample(str(tmp_path / "x.hdr"), (10, 4))
    np.testing.assert_allclose(got, rgba(values), rtol=1e-6)
    assert got.max() > 100  # high dynamic range survives


def test_exr_float_and_luminance(tmp_path: Path, gl) -> None:
    import OpenEXR

    values = (RNG.standard_normal((3, 4, 4)) * 10).astype(np.float32)
    header = {"compression": OpenEXR.ZIP_COMPRESSION, "type": OpenEXR.scanlineimage}
    channels = {"RGBA": values}
    with OpenEXR.File(header, channels) as exr:
        exr.write(str(tmp_path / "c.exr"))
    np.testing.assert_allclose(sample(str(tmp_path / "c.exr"), (4, 3)), values, rtol=1e-6)
    grey = (RNG.random((3, 4)) * 50).astype(np.float32)
    with OpenEXR.File(header, {"Y": grey}) as exr:
        exr.write(str(tmp_path / "y.exr"))
    np.testing.assert_allclose(sample(str(tmp_path / "y.exr"), (4, 3)), rgba(grey), rtol=1e-6)


# -- cube maps ------------------------------------------------------------------------------

SAMPLE_CUBE = """#version 330 core
uniform samplerCube env;
uniform vec3 dirs[{n}];
out vec4 color;
void main() {{ color = texture(env, dirs[int(gl_FragCoord.x)]); }}
"""

FACE_NAMINGS = {
    "px": ("px", "nx", "py", "ny", "pz", "nz"),
    "posx": ("posx", "negx", "posy", "negy", "posz", "negz"),
    "learnopengl": ("right", "left", "top", "bottom", "front", "back"),
    "pos-x": ("pos-x", "neg-x", "pos-y", "neg-y", "pos-z", "neg-z"),
    "unity": ("right", "left", "up", "down", "front", "back"),
}


def gl_face_texel(direction: np.ndarray, size: int) -> tuple[int, int, int]:
    """(face, row, column) that GL's cube-map face table picks for ``direction``; row 0 is
    the first row uploaded (the top of the face image)."""
    x, y, z = direction
    ax, ay, az = abs(x), abs(y), abs(z)
    if ax >= ay and ax >= az:
        face, sc, tc, ma = (0, -z, -y, ax) if x > 0 else (1, z, -y, ax)
    elif ay >= az:
        face, sc, tc, ma = (2, x, z, ay) if y > 0 else (3, x, -z, ay)
    else:
        face, sc, tc, ma = (4, x, -y, az) if z > 0 else (5, -x, -y, az)
    s, t = (sc / ma + 1) / 2, (tc / ma + 1) / 2
    return face, min(int(t * size), size - 1), min(int(s * size), size - 1)


def texel_directions(size: int) -> np.ndarray:
    """A direction through the centre of every texel of every face (from the GL table)."""
    out = []
    centres = (np.arange(size) + 0.5) / size * 2 - 1
    for face in range(6):
        for tc in centres:
            for sc in centres:
                out.append(
                    [
                        (1, -tc, -sc),
                        (-1, -tc, sc),
                        (sc, 1, tc),
                        (sc, -1, -tc),
                        (sc, -tc, 1),
                        (-sc, -tc, -1),
                    ][face]
                )
    return np.array(out, dtype=np.float64)


def sample_cube(value: object, directions: np.ndarray) -> np.ndarray:
    shader = SAMPLE_CUBE.format(n=len(directions))
    image = sw.render(
        fragment=shader,
        size=(len(directions), 1),
        uniforms={"env": value, "dirs": directions.tolist()},
    )
    return image[0]


@pytest.mark.parametrize("naming", list(FACE_NAMINGS))
def test_cube_folder_by_each_naming(tmp_path: Path, gl, naming: str) -> None:
    size = 2
    faces = RNG.integers(0, 256, (6, size, size, 3), dtype=np.uint8)
    folder = tmp_path / "sky"
    folder.mkdir()
    for word, face in zip(FACE_NAMINGS[naming], faces, strict=True):
        Image.fromarray(face, "RGB").save(folder / f"Sky_{word.upper()}.png")
    directions = texel_directions(size)
    got = sample_cube(f"{folder}:filter=nearest", directions)
    expected = [faces[gl_face_texel(d, size)] / 255.0 for d in directions]
    np.testing.assert_allclose(got[:, :3], np.array(expected), atol=1e-6)
    np.testing.assert_allclose(got[:, 3], 1.0)


def equirect_expected(panorama: np.ndarray, direction: np.ndarray) -> np.ndarray:
    """The documented mapping: u = atan2(x, -z) / 2pi + 0.5, v = 0.5 - asin(y) / pi."""
    d = direction / np.linalg.norm(direction)
    u = np.arctan2(d[0], -d[2]) / (2 * np.pi) + 0.5
    v = 0.5 - np.arcsin(d[1]) / np.pi
    height, width = panorama.shape[:2]
    return panorama[min(int(v * height), height - 1), min(int(u * width), width - 1)]


def test_panorama_hdr_to_samplercube_and_sampler2d(tmp_path: Path, gl) -> None:
    # 8 x 4 blocks of 8 x 8 texels: sampled at block centres, resampling cannot blur them
    blocks = RNG.integers(1, 200, (4, 8, 3)) * 2.0 ** RNG.integers(-2, 3, (4, 8, 1))
    panorama = np.repeat(np.repeat(blocks, 8, axis=0), 8, axis=1)
    write_hdr(tmp_path / "pano.hdr", panorama, rle=True)
    lon = (np.arange(8) + 0.5) / 8 * 2 * np.pi - np.pi
    lat = np.array([0.3, 0.1, -0.1, -0.3]) * np.pi  # block centres in v: 1/8, 3/8, ...
    lon_grid, lat_grid = np.meshgrid(lon, lat)
    directions = np.stack(
        [
            np.cos(lat_grid) * np.sin(lon_grid),
            np.sin(lat_grid),
            -np.cos(lat_grid) * np.cos(lon_grid),
        ],
        axis=-1,
    ).reshape(-1, 3)
    expected = np.array([equirect_expected(panorama, d) for d in directions])
    got = sample_cube(str(tmp_path / "pano.hdr"), directions)
    np.testing.assert_allclose(got[:, :3], expected, rtol=1e-5)
    # the same file given to a sampler2D is the flat picture
    flat = sample(str(tmp_path / "pano.hdr"), (64, 32))
    np.testing.assert_allclose(flat, rgba(panorama), rtol=1e-6)


# -- sampler options ------------------------------------------------------------------------

AT = """#version 330 core
uniform sampler2D tex;
uniform vec2 at[{n}];
out vec4 color;
void main() {{ color = texture(tex, at[int(gl_FragCoord.x)]); }}
"""


def sample_at(value: str, points: list[tuple[float, float]]) -> np.ndarray:
    image = sw.render(
        fragment=AT.format(n=len(points)),
        size=(len(points), 1),
        uniforms={"tex": value, "at": [list(p) for p in points]},
    )
    return image[0, :, 0]


@pytest.fixture
def row_png(tmp_path: Path) -> Path:
    """A 4 x 1 grey picture: columns 0.0, 0.2, 0.6, 1.0 (as bytes 0, 51, 153, 255)."""
    Image.fromarray(np.array([[0, 51, 153, 255]], dtype=np.uint8), "L").save(tmp_path / "r.png")
    return tmp_path / "r.png"


def test_wrap_repeat_clamp_mirror(row_png: Path, gl) -> None:
    at = [(1.375, 0.5), (-0.375, 0.5)]  # texel centres of 1.375 -> col 1 / 3 / 2
    columns = np.array([0, 51, 153, 255]) / 255.0
    got = {
        w: sample_at(f"{row_png}:wrap={w},filter=nearest", at)
        for w in ("repeat", "clamp", "mirror")
    }
    np.testing.assert_allclose(got["repeat"], columns[[1, 2]], atol=1e-6)
    np.testing.assert_allclose(got["clamp"], columns[[3, 0]], atol=1e-6)
    np.testing.assert_allclose(got["mirror"], columns[[2, 1]], atol=1e-6)
    # the default is repeat, the project files' default too
    np.testing.assert_allclose(sample_at(f"{row_png}:nearest", at), got["repeat"], atol=1e-6)


def test_filter_nearest_and_linear(row_png: Path, gl) -> None:
    at = [(0.3, 0.5)]  # between texel centres 0.125 (0.0) and 0.375 (0.2), 70% of the way
    nearest = sample_at(f"{row_png}:filter=nearest", at)
    linear = sample_at(f"{row_png}:filter=linear", at)
    np.testing.assert_allclose(nearest, [51 / 255], atol=1e-6)
    np.testing.assert_allclose(linear, [0.7 * 51 / 255], atol=2e-3)  # 8-bit filter weights


MINIFIED = """#version 330 core
uniform sampler2D tex;
out vec4 color;
// 2 x 2 pixels over an 8 x 8 texture: 4 texels a pixel (level 2), at texel centres 0 and 4
void main() { color = texture(tex, (gl_FragCoord.xy - 0.5) / 2.0 + 0.5 / 8.0); }
"""


def test_mipmap_at_a_minified_size(tmp_path: Path, gl) -> None:
    checker = ((np.indices((8, 8)).sum(axis=0) % 2) * 255).astype(np.uint8)
    Image.fromarray(checker, "L").save(tmp_path / "c.png")
    plain = sw.render(fragment=MINIFIED, size=(2, 2), uniforms={"tex": str(tmp_path / "c.png")})
    assert set(np.unique(plain[..., 0])) <= {0.0, 1.0}  # one texel each: no averaging
    for value in (f"{tmp_path / 'c.png'}:mipmap", f"{tmp_path / 'c.png'}:filter=nearest,mipmap"):
        mipmapped = sw.render(fragment=MINIFIED, size=(2, 2), uniforms={"tex": value})
        np.testing.assert_allclose(mipmapped[..., 0], 0.5, atol=2e-3)


def test_flip_y_puts_the_first_row_at_v_zero(tmp_path: Path, gl) -> None:
    Image.fromarray(np.array([[0], [255]], dtype=np.uint8), "L").save(tmp_path / "t.png")
    at = [(0.5, 0.25)]  # the lower half of the texture
    assert sample_at(f"{tmp_path / 't.png'}:nearest", at)[0] == pytest.approx(1.0)
    assert sample_at(f"{tmp_path / 't.png'}:nearest,flip=y", at)[0] == pytest.approx(0.0)


def test_options_do_not_share_a_cached_texture(row_png: Path, gl) -> None:
    at = [(1.375, 0.5)]
    first = sample_at(f"{row_png}:wrap=clamp,nearest", at)
    second = sample_at(f"{row_png}:wrap=repeat,nearest", at)
    assert first[0] != pytest.approx(second[0])


# -- texture sizes --------------------------------------------------------------------------


def test_tex_resolution_uniforms(tmp_path: Path, gl) -> None:
    Image.fromarray(np.zeros((3, 5), dtype=np.uint8), "L").save(tmp_path / "a.png")
    Image.fromarray(np.zeros((7, 2), dtype=np.uint8), "L").save(tmp_path / "b.png")
    shader = """#version 330 core
    uniform sampler2D u_tex0;
    uniform sampler2D u_tex1;
    uniform vec2 u_tex0Resolution;
    uniform vec3 u_tex1Resolution;
    out vec4 color;
    void main() {
        // both pictures are black: sampling them (so that they are bound) adds nothing
        color = vec4(u_tex0Resolution, u_tex1Resolution.xy)
            + texture(u_tex0, vec2(0.5)) + texture(u_tex1, vec2(0.5)).r
            + vec4(0.0, 0.0, 0.0, u_tex1Resolution.z - 1.0);
    }
    """
    got = sw.render(
        fragment=shader,
        size=(1, 1),
        uniforms={"u_tex0": str(tmp_path / "a.png"), "u_tex1": str(tmp_path / "b.png")},
    )
    np.testing.assert_allclose(got[0, 0], [5, 3, 2, 7 + 1])  # texture(u_tex0).a = 1


def test_cli_set_options_and_texture_resolution(tmp_path: Path) -> None:
    Image.fromarray(np.array([[0, 51, 153, 255]], dtype=np.uint8), "L").save(tmp_path / "r.png")
    (tmp_path / "s.frag").write_text(
        """#version 330 core
uniform sampler2D u_tex0;
uniform vec2 u_tex0Resolution;
out vec4 color;
void main() {
    color = vec4(texture(u_tex0, vec2(1.375, 0.5)).r, u_tex0Resolution, 1.0);
}
"""
    )
    result = subprocess.run(
        [sys.executable, "-m", "shaderworks", "render", "-f", "s.frag", "--size", "1x1"]
        + ["--set", "u_tex0=r.png:wrap=clamp,filter=nearest", "-o", "out.npy"],
        cwd=tmp_path,
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert result.returncode == 0, result.stderr
    np.testing.assert_allclose(np.load(tmp_path / "out.npy")[0, 0], [1.0, 4.0, 1.0, 1.0])


def test_cli_texture_flags_are_u_tex_n(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    from shaderworks.cli.main import main

    Image.fromarray(np.full((3, 5), 51, dtype=np.uint8), "L").save(tmp_path / "a.png")
    Image.fromarray(np.full((2, 7), 255, dtype=np.uint8), "L").save(tmp_path / "b.png")
    (tmp_path / "s.frag").write_text(
        """#version 330 core
uniform sampler2D u_tex0;
uniform sampler2D u_tex1;
uniform vec2 u_tex0Resolution;
uniform vec2 u_tex1Resolution;
out vec4 color;
void main() {
    color = vec4(u_tex0Resolution, u_tex1Resolution) * 10.0
        + vec4(texture(u_tex0, vec2(0.5)).r, texture(u_tex1, vec2(0.5)).r, 0.0, 0.0);
}
"""
    )
    monkeypatch.chdir(tmp_path)
    argv = ["render", "-f", "s.frag", "--size", "1x1", "-o", "out.npy"]
    assert main([*argv, "--texture", "a.png", "--texture", "b.png:nearest"]) == 0
    np.testing.assert_allclose(np.load("out.npy")[0, 0], [50.2, 31, 70, 20], atol=1e-5)
    # the n-th --texture and --set u_tex<n> must not both give one sampler
    assert main([*argv, "--texture", "a.png", "--set", "u_tex0=b.png"]) == 2
    # more images than the shader reads: glslViewer ignores the extra ones, so do we (warning)
    three = ["--texture", "a.png", "--texture", "b.png", "--texture", "a.png"]
    capsys.readouterr()
    assert main([*argv, *three]) == 0
    assert "--texture a.png: the shaders declare no sampler u_tex2" in capsys.readouterr().err
    np.testing.assert_allclose(np.load("out.npy")[0, 0], [50.2, 31, 70, 20], atol=1e-5)
    # a name given by hand is still checked: a typo is an error, not a warning
    assert main([*argv, "--set", "u_tex9=a.png"]) == 2
    # the shaders as compiled decide: a sampler declared under a -D define is read
    (tmp_path / "d.frag").write_text(
        "#version 330 core\n#ifdef USE_TEX\nuniform sampler2D u_tex0;\n#endif\n"
        "out vec4 color;\nvoid main() {\n#ifdef USE_TEX\n"
        "    color = texture(u_tex0, vec2(0.5));\n#else\n    color = vec4(1.0);\n#endif\n}\n"
    )
    defined = ["render", "-f", "d.frag", "-D", "USE_TEX", "--size", "1x1", "-o", "d.npy"]
    assert main([*defined, "--texture", "a.png"]) == 0
    np.testing.assert_allclose(np.load("d.npy")[0, 0], [0.2, 0.2, 0.2, 1.0], atol=1e-6)
    # a project given an image its passes do not read: the same warning, not an error
    capsys.readouterr()
    project = ["render", str(examples_root() / "brick-1"), "--size", "8x8", "-o", "p.png"]
    assert main([*project, "--texture", "a.png"]) == 0
    assert "the shaders declare no sampler u_tex0" in capsys.readouterr().err


# -- projects -------------------------------------------------------------------------------


def test_project_texture_table_mirror_and_uniform_options(tmp_path: Path, gl) -> None:
    """``wrap = "mirror"`` in a ``[textures]`` table mirrors (it used to repeat), and a
    ``[uniforms]`` sampler path takes the same ``:options`` as ``--set``."""
    Image.fromarray(np.array([[0, 51, 153, 255]], dtype=np.uint8), "L").save(tmp_path / "r.png")
    (tmp_path / "s.frag").write_text(
        """#version 330 core
uniform sampler2D mirrored;
uniform sampler2D clamped;
out vec4 color;
void main() {
    color = vec4(texture(mirrored, vec2(1.375, 0.5)).r, texture(clamped, vec2(1.375, 0.5)).r,
                 0.0, 1.0);
}
"""
    )
    (tmp_path / "shaderworks.toml").write_text(
        """[project]
size = [1, 1]
[textures.img]
file = "r.png"
wrap = "mirror"
filter = "nearest"
[uniforms]
clamped = "r.png:wrap=clamp,filter=nearest"
[[passes]]
fragment = "s.frag"
inputs = { mirrored = "img" }
"""
    )
    got = sw.render_project(tmp_path)
    np.testing.assert_allclose(got[0, 0, :2], [153 / 255, 1.0], atol=1e-6)


def test_cube_map_filters_across_face_edges(tmp_path: Path, gl) -> None:
    from shaderworks.gl.context import get_context

    if "GL_ARB_seamless_cubemap_per_texture" not in get_context().extensions:
        pytest.skip("the driver cannot filter one cube map across its face edges")
    folder = tmp_path / "sky"
    folder.mkdir()
    for i, word in enumerate(FACE_NAMINGS["px"]):
        grey = np.full((2, 2), 40 * i + 20, dtype=np.uint8)
        Image.fromarray(grey, "L").save(folder / f"{word}.png")
    # just inside +x next to its edge with +z: half +x (20), half +z (180), not +x alone.
    # (llvmpipe filters across edges even without the per-texture switch; a GPU does not)
    got = sample_cube(str(folder), np.array([[1.0, 0.0, 0.999]]))
    assert got[0, 0] == pytest.approx((20 + 180) / 2 / 255, abs=0.02)
    # the switch itself, which is what a GPU needs: read it back from the texture
    import ctypes

    from shaderworks.gl.rawgl import gl_call
    from shaderworks.gl.textures import texture_for_sampler

    cube = texture_for_sampler(str(folder), "samplerCube")
    cube.use(location=0)
    value = ctypes.c_int(0)
    gl_call("glGetTexParameteriv")(0x8513, 0x884F, ctypes.byref(value))  # CUBE_MAP, SEAMLESS
    assert value.value == 1


def test_jpeg_exif_orientation_is_applied(tmp_path: Path, gl) -> None:
    # a phone's photo: stored sideways with orientation 6 ("rotate 90 degrees clockwise")
    stored = np.zeros((16, 24, 3), dtype=np.uint8)
    stored[:8, :8] = 255  # the stored picture's top-left block
    image = Image.fromarray(stored, "RGB")
    exif = image.getexif()
    exif[0x0112] = 6
    image.save(tmp_path / "phone.jpg", exif=exif, quality=100, subsampling=0)
    got = sample(str(tmp_path / "phone.jpg"), (16, 24))
    upright = np.rot90(stored, k=-1) / 255.0  # what every image viewer shows
    np.testing.assert_allclose(got[..., :3], upright, atol=3 / 255)


def test_png_colour_key_transparency(tmp_path: Path, gl) -> None:
    rgb = np.array([[[10, 20, 30], [1, 2, 3]]], dtype=np.uint8)
    Image.fromarray(rgb, "RGB").save(tmp_path / "key.png", transparency=(10, 20, 30))
    got = sample(str(tmp_path / "key.png"), (2, 1))
    np.testing.assert_allclose(got[0, :, 3], [0.0, 1.0])  # the key colour is transparent
    np.testing.assert_allclose(got[0, :, :3], rgb[0] / 255.0, atol=1e-6)
    grey = np.array([[7, 9]], dtype=np.uint8)
    Image.fromarray(grey, "L").save(tmp_path / "keyl.png", transparency=7)
    got = sample(str(tmp_path / "keyl.png"), (2, 1))
    np.testing.assert_allclose(got[0], [[7 / 255] * 3 + [0.0], [9 / 255] * 3 + [1.0]], atol=1e-6)


def test_a_numpy_array_feeds_a_sampler(tmp_path: Path) -> None:
    """The Python API takes an array for a sampler2D/sampler3D: its values, row 0 on top."""
    data = np.arange(2 * 3 * 4, dtype=np.float32).reshape(2, 3, 4) / 24.0
    shader = (
        "#version 330\nuniform sampler2D tex;\nout vec4 c;\n"
        "void main() { c = texelFetch(tex, ivec2(gl_FragCoord.xy), 0); }\n"
    )
    image = sw.render(fragment=shader, size=(3, 2), uniforms={"tex": data})
    np.testing.assert_allclose(image, data, atol=1e-6)  # both row 0 on top
    volume = np.linspace(0, 1, 2 * 2 * 2, dtype=np.float32).reshape(2, 2, 2)
    shader3 = (
        "#version 330\nuniform sampler3D vol;\nout vec4 c;\n"
        "void main() { c = vec4(texelFetch(vol, ivec3(1, 0, 1), 0).r); }\n"
    )
    image = sw.render(fragment=shader3, size=(1, 1), uniforms={"vol": volume})
    assert image[0, 0, 0] == pytest.approx(volume[1, 0, 1])
    cube = (
        "#version 330\nuniform samplerCube env;\nout vec4 c;\n"
        "void main() { c = texture(env, vec3(1.0)); }\n"
    )
    with pytest.raises(sw.ShaderworksError, match="an array can feed a sampler2D or a sampler3D"):
        sw.render(fragment=cube, size=(1, 1), uniforms={"env": data})


def test_a_numpy_array_feeds_glslviewer_passes_and_projects(tmp_path: Path) -> None:
    data = np.full((2, 2, 4), 0.25, np.float32)
    shader = (
        "uniform sampler2D u_buffer0;\nuniform sampler2D u_tex0;\nuniform vec2 u_resolution;\n"
        "void main() {\n    vec2 st = gl_FragCoord.xy / u_resolution;\n#ifdef BUFFER_0\n"
        "    gl_FragColor = texture2D(u_tex0, st) * 2.0;\n#else\n"
        "    gl_FragColor = texture2D(u_buffer0, st) + texture2D(u_tex0, st);\n#endif\n}\n"
    )
    image = sw.render(fragment=shader, size=(2, 2), uniforms={"u_tex0": data})
    np.testing.assert_allclose(image, 0.75, atol=1e-6)
    from shaderworks.project.runner import ProjectRunner

    (tmp_path / "shaderworks.toml").write_text(
        '[project]\nsize = [2, 2]\n[[passes]]\nfragment = "t.frag"\n'
    )
    (tmp_path / "t.frag").write_text(
        "#version 330\nuniform sampler2D tex;\nout vec4 c;\n"
        "void main() { c = texture(tex, vec2(0.5)); }\n"
    )
    runner = ProjectRunner.open(tmp_path, uniforms={"tex": data})
    np.testing.assert_allclose(runner.render_frame(0), 0.25, atol=1e-6)
    first = runner._arrays["tex"][1]
    runner.render_frame(1)
    assert runner._arrays["tex"][1] is first  # uploaded once, not every frame
