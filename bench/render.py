"""Benchmark: fflight.render against Mesa llvmpipe's fixed-function pipeline, same frame, same run.

The scenes: a UV sphere of 1000×1000 vertices (2M triangles) and one of 100×100 (20k
triangles), read from a binary PLY with normals, at 1024×1024, 8 spot lights with
attenuation, local viewer, smooth shading.  Scene and mesh loading are not timed; each
figure is the median of --repeat frames after one warm-up frame.  Also times fflight's
phong shading (Mesa's fixed-function pipeline has none).

    python bench/render.py                    # both sizes, cpu backend
    python bench/render.py --backend gl       # fflight's GLSL backend (moderngl) instead
    python bench/render.py --memory           # peak RSS of a 10M-triangle mesh at 4096²
"""

from __future__ import annotations

import argparse
import resource
import statistics
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

import fflight
from fflight import Light, LightModel, Material, Scene, SceneObject
from fflight.scene.builtin import builtin_mesh
from fflight.scene.document import Camera, RenderSettings
from fflight.scene.mesh import load_mesh


def write_binary_ply(path: Path, mesh) -> None:
    """positions and normals as float32, faces as uchar-count + 3 int32."""
    n, t = mesh.positions.shape[0], mesh.faces.shape[0]
    header = (f"ply\nformat binary_little_endian 1.0\nelement vertex {n}\n"
              "property float x\nproperty float y\nproperty float z\n"
              "property float nx\nproperty float ny\nproperty float nz\n"
              f"element face {t}\nproperty list uchar int vertex_indices\nend_header\n").encode()
    verts = np.hstack([mesh.positions, mesh.normals]).astype("<f4")
    faces = np.empty(t, dtype=[("n", "u1"), ("i", "<i4", (3,))])
    faces["n"], faces["i"] = 3, mesh.faces
    with open(path, "wb") as f:
        f.write(header)
        f.write(verts.tobytes())
        f.write(faces.tobytes())


def bench_scene(size: int, mesh: str = "sphere", base_dir: Path | str = ".", shading: str = "smooth") -> Scene:
    """8 attenuated spot lights around a unit sphere, local viewer (bench/render_gl.py uses it too)."""
    lights = []
    for i in range(8):
        a = 2 * np.pi * i / 8
        pos = np.array([3.0 * np.cos(a), 1.5 * np.sin(3 * a), 3.0 * np.sin(a) + 1.5])
        lights.append(Light(position=(*pos, 1.0), spot_direction=tuple(-pos), spot_cutoff=35.0,
                            spot_exponent=8.0, diffuse=(0.3 + 0.1 * (i % 3), 0.25, 0.4 - 0.04 * i, 1),
                            specular=(0.5, 0.5, 0.5, 1), constant_attenuation=0.8,
                            linear_attenuation=0.1, quadratic_attenuation=0.02))
    return Scene(render=RenderSettings(width=size, height=size, shading=shading),
                 camera=Camera(eye=(0, 0, 3.2), fovy=45, near=0.5, far=20),
                 light_model=LightModel(local_viewer=True), lights=lights,
                 objects=[SceneObject(mesh=mesh, material=Material(specular=(0.8, 0.8, 0.8, 1),
                                                                   shininess=40))],
                 base_dir=Path(base_dir))


def median_ms(fn, repeat: int, warmup: int = 1) -> float:
    """Median wall time of ``repeat`` calls, in ms, after ``warmup`` calls (JIT caches, shader
    variants that llvmpipe compiles over the first draws, first allocations)."""
    for _ in range(warmup):
        fn()
    times = []
    for _ in range(repeat):
        t = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t)
    return 1000 * statistics.median(times)


def run(args) -> None:
    from fflight.oracle import mesa
    from fflight.oracle.mesa_render import FixedFunctionScene
    have_mesa = mesa.available()
    if not have_mesa:
        print(f"Mesa unavailable ({mesa.unavailable_reason()}): timing fflight only")
    draw = fflight.render
    print(f"backend {args.backend}; {args.size}×{args.size}; 8 spot lights, local viewer; "
          f"median of {args.repeat} frames")
    with tempfile.TemporaryDirectory() as tmp:
        for n in args.grids:
            ply = Path(tmp) / f"sphere{n}.ply"
            write_binary_ply(ply, builtin_mesh("sphere", stacks=n, slices=n))
            mesh = load_mesh(ply)
            scene = bench_scene(args.size, ply.name, ply.parent)
            tris = mesh.faces.shape[0]
            ours = median_ms(lambda: draw(scene, meshes=[mesh]), args.repeat)
            phong = median_ms(lambda: draw(scene, meshes=[mesh], shading="phong"), args.repeat)
            line = f"{tris:>9,} triangles: fflight {ours:8.1f} ms   phong {phong:8.1f} ms"
            if have_mesa:
                ff = FixedFunctionScene(scene, args.size, args.size, [mesh])
                theirs = median_ms(ff.draw, args.repeat)
                line += f"   Mesa {theirs:8.1f} ms   fflight/Mesa time {ours / theirs:5.2f}"
                line += f"  ({theirs / ours:4.2f}× Mesa's speed)"
            print(line, flush=True)
    print(f"peak RSS {resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024:.0f} MiB")


def memory(args) -> None:
    n = 2237                                     # 2·n·(n−1) ≈ 10M triangles
    mesh = builtin_mesh("sphere", stacks=n, slices=n)
    scene = bench_scene(4096)
    before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    t = time.perf_counter()
    img = fflight.render(scene, meshes=[mesh])
    took = time.perf_counter() - t
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    print(f"{mesh.faces.shape[0]:,} triangles at 4096²: {took:.1f} s, peak RSS {peak:.0f} MiB "
          f"(after building the mesh: {before:.0f} MiB); image {img.shape}")


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--backend", choices=("cpu", "gl"), default="cpu")
    p.add_argument("--size", type=int, default=1024)
    p.add_argument("--grids", type=int, nargs="+", default=[1000, 100], help="sphere grid sizes (n × n)")
    p.add_argument("--repeat", type=int, default=5)
    p.add_argument("--memory", action="store_true", help="peak memory of 10M triangles at 4096²")
    args = p.parse_args(argv)
    if args.backend == "gl":
        # OSMesa and EGL in one process corrupt each other's memory, so the GL backend's
        # bench draws Mesa's frames in a child process: bench/render_gl.py.
        sys.path.insert(0, str(Path(__file__).parent))
        import render_gl
        return render_gl.main(["--grids", *map(str, args.grids), "--size", str(args.size),
                               "--repeat", str(args.repeat)])
    memory(args) if args.memory else run(args)
    return 0


if __name__ == "__main__":
    sys.exit(main())
