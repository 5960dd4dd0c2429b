"""Timing of ``fflight.shade`` on the kernel path (not a test; fflight only, no Mesa).

    PYTHONPATH=src python bench/shade_kernel.py [--n 1000000] [--lights 8] [--calls 7]
                                                [--dtype float32] [--rss]

The work of the lighting issue: N float32 eye-space vertices, a random cloud in front of
the eye, unit normals facing roughly the eye; ``--lights`` positional spotlights with
attenuation (k0, k1, k2 all nonzero), local viewer, separate specular, shininess in
[20, 100], spot exponents in [5, 30].  Prints the median of ``--calls`` calls of
``fflight.shade`` after a warm-up call (JIT compilation or cache load), in ms and in
M vertex-lights/s, and the time of the kernel alone.  ``--rss`` also prints the peak RSS of the calls (on Linux, the set-up excluded).
"""

from __future__ import annotations

import argparse
import resource
import time

import numba
import numpy as np

import fflight
from fflight import Light, Lighting, LightModel, Material


def workload(n: int, n_lights: int, dtype=np.float32, seed: int = 0):
    """(lighting, positions (n, 3), normals (n, 3)) of the benchmark."""
    rng = np.random.default_rng(seed)
    V = np.empty((n, 3), dtype=dtype)
    V[:, 0] = rng.uniform(-4.0, 4.0, n)
    V[:, 1] = rng.uniform(-4.0, 4.0, n)
    V[:, 2] = rng.uniform(-12.0, -2.0, n)
    nrm = -V / np.linalg.norm(V, axis=1, keepdims=True) + rng.normal(0.0, 0.4, (n, 3)).astype(dtype)
    nrm /= np.linalg.norm(nrm, axis=1, keepdims=True)
    lights = []
    for _ in range(n_lights):
        pos = [rng.uniform(-5, 5), rng.uniform(-5, 5), rng.uniform(-2, 3)]
        target = [rng.uniform(-2, 2), rng.uniform(-2, 2), -7.0]
        lights.append(Light.spot(
            pos, (np.subtract(target, pos)).tolist(), cutoff=float(rng.uniform(25, 60)),
            exponent=float(rng.uniform(5, 30)),
            ambient=(0.05, 0.05, 0.05, 1.0), diffuse=tuple(rng.uniform(0.3, 1.0, 3)) + (1.0,),
            specular=(1.0, 1.0, 1.0, 1.0),
            constant_attenuation=1.0, linear_attenuation=0.05, quadratic_attenuation=0.01))
    lighting = Lighting(
        lights=lights,
        material=Material(ambient=(0.2, 0.2, 0.2, 1), diffuse=(0.8, 0.7, 0.6, 1),
                          specular=(0.6, 0.6, 0.6, 1), shininess=float(rng.uniform(20, 100))),
        light_model=LightModel(local_viewer=True, color_control="separate_specular_color"))
    return lighting, V.astype(dtype), nrm.astype(dtype)


def median_time(fn, calls: int) -> float:
    fn()                                            # warm-up: JIT compile or cache load
    times = []
    for _ in range(calls):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return float(np.median(times))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--n", type=int, default=1_000_000)
    ap.add_argument("--lights", type=int, default=8)
    ap.add_argument("--calls", type=int, default=7)
    ap.add_argument("--dtype", default="float32", choices=("float32", "float64"))
    ap.add_argument("--rss", action="store_true", help="print the peak RSS (run alone for a clean figure)")
    args = ap.parse_args()

    lighting, V, n = workload(args.n, args.lights, np.dtype(args.dtype))
    vl = args.n * args.lights
    rss_before = _reset_peak_rss() if args.rss else None
    t_shade = median_time(lambda: fflight.shade(lighting, V, n, backend="kernel"), args.calls)

    from fflight.lighting._dispatch import shade_kernel
    t_kernel = median_time(lambda: shade_kernel(lighting, V, n), args.calls)

    print(f"fflight.shade, {args.n} vertices x {args.lights} lights, {args.dtype}, "
          f"{numba.get_num_threads()} threads ({numba.threading_layer()})")
    print(f"  shade():        {t_shade * 1e3:8.2f} ms median of {args.calls}   "
          f"{vl / t_shade / 1e6:8.1f} M vertex-lights/s")
    print(f"  kernel path:    {t_kernel * 1e3:8.2f} ms (without shade()'s validation)   "
          f"{vl / t_kernel / 1e6:8.1f} M vertex-lights/s")
    if args.rss:
        peak = _status_kib("VmHWM")
        what = "since the inputs were made" if rss_before is not None else "of the process (no clear_refs)"
        print(f"  peak RSS:       {peak / 1024:8.1f} MiB {what}; RSS before the calls "
              f"{(rss_before or 0) / 1024:.1f} MiB; inputs {(V.nbytes + n.nbytes) / 2**20:.1f} MiB, "
              f"one call's outputs {2 * args.n * 4 * V.itemsize / 2**20:.1f} MiB")


def _status_kib(field: str) -> int:
    """A field of /proc/self/status in KiB (ru_maxrss where there is no /proc)."""
    try:
        with open("/proc/self/status") as f:
            for line in f:
                if line.startswith(field + ":"):
                    return int(line.split()[1])
    except OSError:
        pass
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss


def _reset_peak_rss():
    """Reset the peak RSS (Linux: clear_refs 5) so that it measures shade, not the set-up.

    Returns the RSS now in KiB, or None where the peak cannot be reset.
    """
    try:
        with open("/proc/self/clear_refs", "w") as f:
            f.write("5")
    except OSError:
        return None
    return _status_kib("VmRSS")


if __name__ == "__main__":
    main()
