"""``shaderworks ao-bake``: object-space ambient occlusion baked into a mesh (slides 51-53)."""

from __future__ import annotations

import argparse
from typing import Any

from shaderworks.cli.main import bounded_int, positive_float, positive_int

# above this the bake takes minutes on a software renderer for no visible gain
MAX_DIRECTIONS = 65536


def add_ao_bake_parser(sub: Any) -> None:  # Any: argparse's private subparsers action
    """Add the ``ao-bake`` command to the CLI's subparsers."""
    from shaderworks.bake.ao import DEFAULT_RESOLUTION, MAX_LIGHTMAP

    bake = sub.add_parser(
        "ao-bake",
        help="bake object-space ambient occlusion into a mesh's vertex colours (and a light map)",
        description="Render the mesh's layers from --directions directions spread over the "
        "sphere and store each vertex's accessibility A (1 open, 0 occluded; cosine-weighted, "
        "occluders counted within --radius) as its vertex colour (A, A, A, 1), which shaders "
        "read as vColor. With --lightmap SIZE also a SIZE x SIZE light map laid out by the "
        "mesh's UVs (they must not overlap).",
    )
    bake.add_argument("mesh", help="a built-in mesh name (knot, vase, ...) or a mesh file")
    bake.add_argument(
        "--radius",
        type=positive_float("--radius"),
        required=True,
        help="feeler length R in the mesh's units: occluders farther away do not count",
    )
    bake.add_argument(
        "--directions",
        type=positive_int("--directions", MAX_DIRECTIONS),
        default=256,
        help="number of directions D (more: less noise; 256 gives MAE ~0.01)",
    )
    bake.add_argument(
        "--resolution",
        type=bounded_int("--resolution", 16, 4096),
        default=DEFAULT_RESOLUTION,
        help="side of each direction's layer map in texels",
    )
    bake.add_argument(
        "--lightmap",
        type=bounded_int("--lightmap", 8, MAX_LIGHTMAP),
        metavar="SIZE",
        help="also bake a SIZE x SIZE light map (needs non-overlapping UVs)",
    )
    bake.add_argument(
        "--lightmap-output",
        metavar="PATH",
        help="where the light map goes (.png, .exr or .npy; default: next to -o, "
        "NAME_lightmap.png)",
    )
    bake.add_argument("--seed", type=bounded_int("--seed", 0, 2**32 - 1), default=0, help="seed")
    bake.add_argument("-o", "--output", default="out/baked.ply", help="baked mesh, .ply or .glb")


def cmd_ao_bake(args: argparse.Namespace) -> int:
    import time

    from shaderworks.bake import bake_ao, save_baked, save_lightmap
    from shaderworks.bake.files import check_baked_path, check_lightmap_path
    from shaderworks.errors import InputError
    from shaderworks.progress import progress_bar
    from shaderworks.scene.mesh import load_mesh

    output = check_baked_path(args.output)
    lightmap_output = None
    if args.lightmap is not None:
        lightmap_output = check_lightmap_path(
            args.lightmap_output or output.with_name(output.stem + "_lightmap.png")
        )
    elif args.lightmap_output is not None:
        raise InputError(
            "--lightmap-output without --lightmap", hint="add --lightmap SIZE, e.g. 512"
        )
    mesh = load_mesh(args.mesh)
    start = time.perf_counter()
    with progress_bar() as bar:
        task = bar.add_task(f"baking AO of {mesh.name}", total=args.directions)

        def advance(done: int, total: int) -> None:
            bar.update(task, completed=done, total=total)

        baked = bake_ao(
            mesh,
            radius=args.radius,
            directions=args.directions,
            seed=args.seed,
            resolution=args.resolution,
            lightmap=args.lightmap,
            progress=advance,
        )
    seconds = time.perf_counter() - start
    written = [save_baked(baked, output)]
    if lightmap_output is not None:
        written.append(save_lightmap(baked, lightmap_output))
    a = baked.accessibility
    print(
        f"ao-bake {mesh.name}: {mesh.vertex_count} vertices x {args.directions} directions, "
        f"R = {args.radius:g}: mean A {float(a.mean()):.4f}, min {float(a.min()):.4f} "
        f"({seconds:.1f} s); wrote {', '.join(str(p) for p in written)}"
    )
    return 0
