"""The engine stays right over many renders: caches that never lie, objects never freed while
held, bounded growth, and the one-thread rule of the GL context."""

from __future__ import annotations

import os
import threading
from pathlib import Path

import numpy as np
import pytest

import shaderworks as sw
from shaderworks.api import Renderer, make_draw
from shaderworks.errors import GLThreadError, GLWorkerError, InputError
from shaderworks.gl.session import BoundedCache, session
from shaderworks.soak import distinct_source, distinct_sources_step, soak

COLOR_FRAG = """#version 330 core
#include "color.glsl"
out vec4 fragColor;
void main() { fragColor = shade(); }
"""

FLAT_VERT = """#version 330 core
layout(location = 0) in vec3 vPosition;
uniform mat4 ModelViewProjectionMatrix;
void main() { gl_Position = ModelViewProjectionMatrix * vec4(vPosition, 1.0); }
"""
WHITE_FRAG = "#version 330 core\nout vec4 c;\nvoid main() { c = vec4(1.0); }\n"


def _color_include(folder: Path, red: float) -> Path:
    path = folder / "color.glsl"
    path.write_text(f"vec4 shade() {{ return vec4({red:.2f}, 0.0, 0.0, 1.0); }}\n")
    return path


# -- caches that never lie -------------------------------------------------------------------


def test_editing_an_included_file_changes_the_next_render(tmp_path: Path, gl) -> None:
    main = tmp_path / "main.frag"
    main.write_text(COLOR_FRAG)
    _color_include(tmp_path, 0.25)
    first = sw.render(fragment=main, size=(4, 4))
    include = _color_include(tmp_path, 0.75)
    second = sw.render(fragment=main, size=(4, 4))
    assert first[0, 0, 0] == pytest.approx(0.25, abs=1e-3)
    assert second[0, 0, 0] == pytest.approx(0.75, abs=1e-3)
    # same size, same modification time (a quick edit on a coarse clock): still seen
    stamp = include.stat().st_mtime_ns
    include.write_text("vec4 shade() { return vec4(0.50, 0.0, 0.0, 1.0); }\n")
    os.utime(include, ns=(stamp, stamp))
    third = sw.render(fragment=main, size=(4, 4))
    assert third[0, 0, 0] == pytest.approx(0.5, abs=1e-3)


def test_inline_source_including_a_file_sees_the_edit(tmp_path: Path, gl) -> None:
    _color_include(tmp_path, 0.25)
    first = sw.render(fragment=COLOR_FRAG, size=(2, 2), project_root=tmp_path)
    _color_include(tmp_path, 1.0)
    second = sw.render(fragment=COLOR_FRAG, size=(2, 2), project_root=tmp_path)
    assert (first[0, 0, 0], second[0, 0, 0]) == pytest.approx((0.25, 1.0), abs=1e-3)


def test_touching_an_include_reuses_the_program_and_an_edit_does_not(tmp_path: Path, gl) -> None:
    include = _color_include(tmp_path, 0.5)
    first = sw.check(fragment=COLOR_FRAG, project_root=tmp_path)
    later = include.stat().st_mtime_ns + 5 * 10**9
    os.utime(include, ns=(later, later))  # touched, same text: preprocesses to the same program
    second = sw.check(fragment=COLOR_FRAG, project_root=tmp_path)
    assert second.program is first.program
    _color_include(tmp_path, 0.9)
    third = sw.check(fragment=COLOR_FRAG, project_root=tmp_path)
    assert third.program is not first.program


def test_meshes_are_immutable_and_shared() -> None:
    sphere = sw.load_mesh("sphere")
    assert sw.load_mesh("sphere") is sphere
    with pytest.raises(ValueError, match="read-only"):
        sphere.positions *= 2.0
    with pytest.raises(AttributeError):
        sphere.positions = sphere.positions * 2.0  # type: ignore[misc]
    assert not sphere.indices.flags.writeable


def test_a_users_arrays_are_copied_not_frozen() -> None:
    positions = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0]], dtype=np.float32)
    mesh = sw.Mesh.from_arrays(positions, np.array([[0, 1, 2]]))
    positions[1, 0] = 5.0  # the caller may go on using their array
    assert positions.flags.writeable
    assert mesh.positions[1, 0] == 1.0


def test_a_replaced_mesh_renders_differently(gl) -> None:
    quad = sw.load_mesh("quad")
    small = quad.replace(positions=quad.positions * 0.5)
    kwargs = dict(
        vertex=FLAT_VERT, fragment=WHITE_FRAG, size=(16, 16), camera="eye=0,0,3;target=0,0,0;fov=60"
    )
    big_image = sw.render(mesh=quad, **kwargs)
    small_image = sw.render(mesh=small, **kwargs)
    assert small_image[..., 3].sum() < big_image[..., 3].sum()
    assert small.tangents is not None and not small.tangents.flags.writeable


def test_an_edited_mesh_file_is_loaded_again(tmp_path: Path) -> None:
    path = tmp_path / "tri.obj"
    path.write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
    first = sw.load_mesh(path)
    assert sw.load_mesh(path) is first
    path.write_text("v 0 0 0\nv 2 0 0\nv 0 2 0\nf 1 2 3\n")
    second = sw.load_mesh(path)
    assert second is not first
    assert float(second.positions.max()) == pytest.approx(2.0)


def test_an_edited_texture_file_is_loaded_again(tmp_path: Path, gl) -> None:
    from PIL import Image

    path = tmp_path / "tex.png"
    frag = "uniform sampler2D tex; out vec4 c; void main() { c = texture(tex, vec2(0.5)); }"
    frag = "#version 330 core\n" + frag
    Image.new("RGB", (2, 2), (255, 0, 0)).save(path)
    first = sw.render(fragment=frag, size=(2, 2), uniforms={"tex": str(path)})
    Image.new("RGB", (2, 2), (0, 0, 255)).save(path)
    os.utime(path, ns=(path.stat().st_mtime_ns + 10**9,) * 2)
    second = sw.render(fragment=frag, size=(2, 2), uniforms={"tex": str(path)})
    assert first[0, 0, :3] == pytest.approx((1, 0, 0), abs=1e-3)
    assert second[0, 0, :3] == pytest.approx((0, 0, 1), abs=1e-3)
    keys = [k for k in session().textures._entries if k[1] == str(path.resolve())]
    assert len(keys) == 1  # the old version left the cache


# -- never freed while held ------------------------------------------------------------------


def _renderer(value: float, size: tuple[int, int] = (8, 8)) -> Renderer:
    fragment = f"#version 330 core\nout vec4 c;\nvoid main() {{ c = vec4({value:.3f}); }}\n"
    return Renderer(make_draw(fragment=fragment, size=size))


def test_a_held_renderer_survives_renders_at_other_sizes(gl) -> None:
    held = _renderer(0.5)
    assert held.frame()[0, 0, 0] == pytest.approx(0.5)
    for index in range(40):
        sw.render(fragment=distinct_source(index), size=(9 + index, 7 + index))
    assert held.frame()[0, 0, 0] == pytest.approx(0.5)
    held.close()
    with pytest.raises(InputError, match="closed"):
        held.frame()


def test_two_renderers_of_one_size_have_their_own_targets(gl) -> None:
    a, b = _renderer(0.25), _renderer(0.75)
    assert a.target is not b.target
    assert a.target.framebuffer is not b.target.framebuffer
    image_a = a.frame()
    b.frame()
    assert np.array_equal(a.target.read(), image_a)  # b drew into its own target
    a.close()
    b.close()


def test_a_closed_renderers_target_is_reused(gl) -> None:
    first = _renderer(0.1, (13, 11))
    target = first.target
    first.close()
    second = _renderer(0.2, (13, 11))
    assert second.target is target
    second.close()


def test_held_objects_survive_cache_eviction_and_clear(gl) -> None:
    held = _renderer(0.375)
    mesh_holder = sw.load_mesh("torus")
    quad_vert = FLAT_VERT
    torus = Renderer(
        make_draw(vertex=quad_vert, fragment=WHITE_FRAG, mesh=mesh_holder, size=(16, 16))
    )
    limit = session().programs.max_items
    for index in range(limit + 10):  # every program cached before is evicted
        sw.check(fragment=distinct_source(10_000 + index))
    for index in range(session().meshes.max_items + 5):  # and every mesh buffer
        sw.render(
            vertex=FLAT_VERT,
            fragment=WHITE_FRAG,
            mesh=sw.load_mesh("sphere", segments=8 + index),
            size=(4, 4),
        )
    assert session().programs.stats().evictions > 0
    assert held.frame()[0, 0, 0] == pytest.approx(0.375)
    assert torus.frame()[..., 3].sum() > 0
    sw.gl_session().clear()
    assert held.frame()[0, 0, 0] == pytest.approx(0.375)
    assert torus.frame()[..., 3].sum() > 0
    held.close()
    torus.close()


def test_caches_stay_within_their_limits(gl) -> None:
    for index in range(100):
        sw.render(fragment=distinct_source(20_000 + index), size=(3 + index % 17, 5))
    for name, stats in sw.gl_session().stats().items():
        assert stats.items <= stats.max_items, name
        assert stats.items <= 1 or stats.bytes <= stats.max_bytes, name


def test_bounded_cache_evicts_by_items_and_bytes() -> None:
    evicted: list[str] = []
    cache: BoundedCache[str, int] = BoundedCache(
        "test", max_items=3, max_bytes=100, on_evict=lambda k, v: evicted.append(k)
    )
    for key in "abc":
        cache.put(key, 1, 10)
    assert cache.get("a") == 1  # now the most recent
    cache.put("d", 1, 10)
    assert evicted == ["b"]
    cache.put("e", 1, 95)  # too many bytes: the oldest go until it fits
    assert "e" in cache and cache.nbytes <= 100
    assert evicted == ["b", "c", "a", "d"]
    cache.put("huge", 1, 1000)  # larger than the limit alone: kept, alone
    assert len(cache) == 1 and cache.get("huge") == 1


# -- growth without bound ------------------------------------------------------------------


def test_distinct_sources_do_not_grow_memory(gl) -> None:
    result = soak("distinct sources", distinct_sources_step((16, 16)), 300, warmup=120)
    assert result.growth < 40 * 2**20, result.line()
    assert session().programs.stats().items <= session().programs.max_items


def test_render_project_does_not_pile_up_meshes(gl) -> None:
    from importlib import resources

    outline = Path(str(resources.files("shaderworks") / "examples" / "outline"))
    before = session().meshes.stats()
    for _ in range(30):
        sw.render_project(outline, size=(32, 32))
    after = session().meshes.stats()
    assert after.items <= max(before.items, 1) + 2  # the same (cached, immutable) mesh
    assert after.misses - before.misses <= 2


# -- threads ---------------------------------------------------------------------------------


def test_another_thread_gets_a_clear_error(gl) -> None:
    errors: list[BaseException] = []

    def work() -> None:
        try:
            sw.render(fragment=WHITE_FRAG, size=(2, 2))
        except BaseException as exc:
            errors.append(exc)

    thread = threading.Thread(target=work, name="not-the-gl-thread")
    thread.start()
    thread.join()
    assert len(errors) == 1 and isinstance(errors[0], GLThreadError)
    message = str(errors[0])
    assert "not-the-gl-thread" in message and threading.current_thread().name in message
    assert "GLWorker" in message


def test_gl_worker_serves_many_threads_and_gives_the_context_back(gl) -> None:
    results: dict[int, float] = {}

    with sw.GLWorker() as worker:

        def work(index: int) -> None:
            fragment = f"#version 330 core\nout vec4 c;\nvoid main() {{ c = vec4({index / 10}); }}"
            results[index] = float(worker.call(sw.render, fragment=fragment, size=(2, 2))[0, 0, 0])

        threads = [threading.Thread(target=work, args=(i,)) for i in range(6)]
        for thread in threads:
            thread.start()
        for thread in threads:
            thread.join()
        assert session().owner is not None and session().owner[0] == worker.thread.ident
        with pytest.raises(sw.GLSLError):  # errors reach the caller
            worker.call(sw.check, fragment="#version 330 core\nvoid main() { nope; }")
    assert results == pytest.approx({i: i / 10 for i in range(6)}, abs=1e-3)
    # the worker let go: this thread takes the context back on its next use
    assert sw.render(fragment=WHITE_FRAG, size=(2, 2))[0, 0, 0] == 1.0
    assert session().owner[0] == threading.get_ident()
    with pytest.raises(GLWorkerError, match="closed"):
        worker.submit(sw.render, fragment=WHITE_FRAG)


def test_the_gl_layer_reads_the_one_vocabulary() -> None:
    import moderngl

    from shaderworks import vocabulary
    from shaderworks.gl import draw, targets

    assert draw.MODES is vocabulary.GL_MODES
    assert targets.COLOR_FORMATS is vocabulary.COLOR_FORMATS
    for name, mode in vocabulary.GL_MODES.items():
        assert getattr(moderngl, name.upper()) == mode, name
    assert set(draw._BLEND_FUNCTIONS) == set(vocabulary.BlendMode) - {vocabulary.BlendMode.NONE}


def test_editing_the_main_file_in_place_is_seen(tmp_path: Path, gl) -> None:
    main = tmp_path / "main.frag"
    main.write_text("#version 330 core\nout vec4 c;\nvoid main() { c = vec4(0.25); }\n")
    first = sw.render(fragment=main, size=(2, 2))
    stamp = main.stat().st_mtime_ns
    main.write_text("#version 330 core\nout vec4 c;\nvoid main() { c = vec4(0.75); }\n")
    os.utime(main, ns=(stamp, stamp))  # same size, same time stamp
    second = sw.render(fragment=main, size=(2, 2))
    assert (first[0, 0, 0], second[0, 0, 0]) == pytest.approx((0.25, 0.75))


def test_driver_extension_macros_decide_which_include_is_read(tmp_path: Path, gl) -> None:
    if "GL_ARB_gpu_shader5" not in gl.extensions:
        pytest.skip("the driver lacks GL_ARB_gpu_shader5")
    (tmp_path / "color.glsl").write_text("vec4 shade() { return vec4(0.5); }\n")
    fragment = (
        "#version 330 core\n"
        "#ifdef GL_ARB_gpu_shader5\n"  # defined by the driver without any #extension line
        '#include "color.glsl"\n'
        "#else\n"
        '#include "missing.glsl"\n'
        "#endif\n"
        "out vec4 c;\nvoid main() { c = shade(); }\n"
    )
    image = sw.render(fragment=fragment, size=(2, 2), project_root=tmp_path)
    assert image[0, 0, 0] == pytest.approx(0.5)


def test_geometry_layout_check_ignores_inactive_code(gl) -> None:
    geometry = (
        "#version 330 core\nlayout(points) in;\n"
        "#if 0\nlayout(points, max_vertices = 1) out;\n#endif\n"
        "void main() { gl_Position = gl_in[0].gl_Position; EmitVertex(); }\n"
    )
    with pytest.raises(sw.GLSLError, match="max_vertices"):
        sw.check(vertex=FLAT_VERT, geometry=geometry, fragment=WHITE_FRAG, primitive="points")


# -- found in review: keys, lifetimes and threads ----------------------------------------


def test_the_same_relative_name_in_another_folder_is_another_program(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, gl
) -> None:
    for folder, red in (("a", 1.0), ("b", 0.0)):
        (tmp_path / folder).mkdir()
        (tmp_path / folder / "main.frag").write_text(COLOR_FRAG)
        _color_include(tmp_path / folder, red)
    monkeypatch.chdir(tmp_path / "a")
    first = sw.render(fragment="main.frag", size=(2, 2))
    monkeypatch.chdir(tmp_path / "b")
    second = sw.render(fragment="main.frag", size=(2, 2))
    inline = sw.render(fragment=COLOR_FRAG, size=(2, 2))  # includes from the working folder
    assert (first[0, 0, 0], second[0, 0, 0], inline[0, 0, 0]) == pytest.approx((1, 0, 0))


def test_a_closer_include_created_later_wins(tmp_path: Path, gl) -> None:
    (tmp_path / "sub").mkdir()
    _color_include(tmp_path, 1.0)  # found at the project root at first
    (tmp_path / "sub" / "a.glsl").write_text('#include "color.glsl"\n')
    fragment = (
        '#version 330 core\n#include "sub/a.glsl"\nout vec4 c;\nvoid main() { c = shade(); }\n'
    )
    first = sw.render(fragment=fragment, size=(2, 2), project_root=tmp_path)
    _color_include(tmp_path / "sub", 0.5)  # now next to the including file: it wins
    second = sw.render(fragment=fragment, size=(2, 2), project_root=tmp_path)
    assert (first[0, 0, 0], second[0, 0, 0]) == pytest.approx((1.0, 0.5))


def test_the_default_camera_does_not_keep_meshes_alive(gl) -> None:
    import gc
    import weakref

    mesh = sw.load_mesh("sphere", segments=7)
    sw.render(vertex=FLAT_VERT, fragment=WHITE_FRAG, mesh=mesh.replace(name="x"), size=(2, 2))
    probe = mesh.replace(name="probe")
    ref = weakref.ref(probe)
    sw.render(vertex=FLAT_VERT, fragment=WHITE_FRAG, mesh=probe, size=(2, 2))
    del probe
    gc.collect()
    assert ref() is None


def test_frozen_mesh_arrays_cannot_be_made_writeable_again() -> None:
    positions = sw.load_mesh("cube").positions
    with pytest.raises(ValueError):
        positions.flags.writeable = True


def test_a_finished_owner_thread_lets_go_of_the_context(gl) -> None:
    results: list[float] = []

    def render_once() -> None:
        results.append(float(sw.render(fragment=WHITE_FRAG, size=(2, 2))[0, 0, 0]))

    with sw.GLWorker():  # hand the context away from the test's thread...
        pass
    thread = threading.Thread(target=render_once, name="short-lived")
    thread.start()  # ...to a thread that takes it and ends without letting go
    thread.join()
    assert results == [1.0]
    assert sw.render(fragment=WHITE_FRAG, size=(2, 2))[0, 0, 0] == 1.0  # taken back
    assert session().owner is not None and session().owner[0] == threading.get_ident()


def test_a_dropped_worker_gives_the_context_back(gl) -> None:
    import gc

    worker = sw.GLWorker()
    thread = worker.thread
    del worker  # never closed
    gc.collect()
    thread.join(timeout=10)
    assert not thread.is_alive()
    assert sw.render(fragment=WHITE_FRAG, size=(2, 2))[0, 0, 0] == 1.0


def test_a_second_worker_cannot_take_a_held_context(gl) -> None:
    with sw.GLWorker() as first:
        with pytest.raises(GLThreadError):
            sw.GLWorker()  # from a thread that does not hold the context
        assert first.call(sw.render, fragment=WHITE_FRAG, size=(2, 2))[0, 0, 0] == 1.0


def _crash() -> None:
    import ctypes

    ctypes.string_at(0)  # a segmentation fault, as a driver crash would be


def _sleep(seconds: float) -> float:
    import time

    time.sleep(seconds)
    return seconds


def test_process_worker_survives_crashes_and_hangs(gl) -> None:
    with sw.ProcessGLWorker() as worker:
        image = worker.call(sw.render, fragment=WHITE_FRAG, size=(3, 2))
        assert image.shape == (2, 3, 4) and image[0, 0, 0] == 1.0
        with pytest.raises(sw.GLSLError, match="undeclared|nope"):  # errors come back whole
            worker.call(sw.check, fragment="#version 330 core\nvoid main() { nope; }")
        first = worker.pid
        with pytest.raises(GLWorkerError, match="SIGSEGV"):
            worker.call(_crash)
        assert worker.call(sw.render, fragment=WHITE_FRAG, size=(2, 2))[0, 0, 0] == 1.0
        assert worker.pid != first and worker.restarts == 1
        with pytest.raises(GLWorkerError, match="ran past 0.5 s"):
            worker.call(_sleep, 30, timeout=0.5)
        assert worker.call(_sleep, 0.01) == 0.01
        with pytest.raises(GLWorkerError, match="cannot send"):
            worker.call(lambda: 1)
    with pytest.raises(GLWorkerError, match="closed"):
        worker.call(_sleep, 0)
