#!/usr/bin/python3
"""isokit marching cubes against vtkFlyingEdges3D (normals on) and skimage.measure.marching_cubes.

Writes each volume once as raw float32 (x fastest) with bench_marching_cubes --write, so all three
tools read the same voxels, then runs every tool in its own process (so that peak memory is its
own) REPEAT times and keeps the fastest run. Prints per-stage times, triangles/s, peak memory
above the loaded volume, and the ratios.

  /usr/bin/python3 tests/bench/mc_vs_vtk_skimage.py BUILD_DIR [--threads 2] [--repeat 3]
      [--volumes sample:torus,sample:marschner-lobb:512x512x512] [--no-skimage]
"""
import argparse
import json
import os
import resource
import subprocess
import sys
import time


def rss_bytes():
    with open("/proc/self/status") as f:
        for line in f:
            if line.startswith("VmRSS:"):
                return int(line.split()[1]) * 1024
    return 0


def peak_bytes():
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024


def load(path, dims):
    import numpy as np
    nx, ny, nz = dims
    return np.fromfile(path, dtype=np.float32).reshape(nz, ny, nx)


def run_vtk(path, dims, iso, threads, repeat):
    import vtk_peer
    vol = load(path, dims)
    image = vtk_peer.image(vol.ravel(), dims, name="v")
    backend = vtk_peer.set_threads(threads)
    base = rss_bytes()
    best = None
    for _ in range(repeat):
        fe = vtk_peer.flying_edges(image, iso)
        start = vtk_peer.clock()
        fe.Update()
        dt, dc = vtk_peer.since(start)
        out = fe.GetOutput()
        tris = out.GetNumberOfCells()
        if best is None or dt < best["total_s"]:
            best = {"total_s": dt, "cpu_s": dc, "triangles": tris, "vertices": out.GetNumberOfPoints()}
        del fe, out
    best["peak_bytes"] = peak_bytes() - base
    best["backend"] = backend
    return best


def run_skimage(path, dims, iso, repeat):
    from skimage import measure
    vol = load(path, dims)
    base = rss_bytes()
    best = None
    for _ in range(repeat):
        t, c = time.perf_counter(), time.process_time()
        verts, faces, normals, values = measure.marching_cubes(vol, level=iso)
        dt, dc = time.perf_counter() - t, time.process_time() - c
        if best is None or dt < best["total_s"]:
            best = {"total_s": dt, "cpu_s": dc, "triangles": len(faces), "vertices": len(verts)}
        del verts, faces, normals, values
    best["peak_bytes"] = peak_bytes() - base
    return best


def run_isokit(bench, path, dims, iso, flt, threads, repeat):
    out = subprocess.run([bench, path, *map(str, dims), repr(iso), flt, str(threads), str(repeat)],
                         check=True, capture_output=True, text=True).stdout
    runs = [json.loads(l) for l in out.splitlines() if l.strip()]
    best = min(runs, key=lambda r: r["total_s"])
    best["peak_bytes"] = max(r["peak_bytes"] for r in runs)
    return best


def child(args):
    dims = tuple(int(x) for x in args.child_dims.split(","))
    if args.child == "vtk":
        r = run_vtk(args.child_path, dims, args.child_iso, args.threads, args.repeat)
    else:
        r = run_skimage(args.child_path, dims, args.child_iso, args.repeat)
    print(json.dumps(r))


def in_child(tool, path, dims, iso, args):
    cmd = [sys.executable, os.path.abspath(__file__), args.build, "--child", tool, "--child-path", path,
           "--child-dims", ",".join(map(str, dims)), "--child-iso", repr(iso), "--threads", str(args.threads),
           "--repeat", str(args.repeat)]
    return json.loads(subprocess.run(cmd, check=True, capture_output=True, text=True).stdout)


def mib(b):
    return b / 2**20


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("build")
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--volumes", default="sample:torus,sample:marschner-lobb:512x512x512")
    ap.add_argument("--filters", default="central,goss:4:7")
    ap.add_argument("--no-skimage", action="store_true")
    ap.add_argument("--workdir", default="/tmp/isokit-mc-bench")
    ap.add_argument("--child")
    ap.add_argument("--child-path")
    ap.add_argument("--child-dims")
    ap.add_argument("--child-iso", type=float)
    args = ap.parse_args()
    if args.child:
        return child(args)
    bench = os.path.join(args.build, "tests", "bench_marching_cubes")
    os.makedirs(args.workdir, exist_ok=True)
    for spec in args.volumes.split(","):
        path = os.path.join(args.workdir, spec.replace(":", "_") + ".raw")
        info = json.loads(subprocess.run([bench, "--write", spec, path], check=True, capture_output=True,
                                         text=True).stdout)
        dims, iso = info["dims"], info["iso"]
        vol_bytes = dims[0] * dims[1] * dims[2] * 4
        print(f"\n== {spec} {dims[0]}x{dims[1]}x{dims[2]} f32 ({mib(vol_bytes):.0f} MiB), iso {iso}, "
              f"{args.threads} threads, best of {args.repeat}")
        vtk = in_child("vtk", path, dims, iso, args)
        ski = None if args.no_skimage else in_child("skimage", path, dims, iso, args)
        rows = []
        results = {}
        for flt in args.filters.split(","):
            r = run_isokit(bench, path, dims, iso, flt, args.threads, args.repeat)
            results[flt] = r
            rows.append((f"isokit {flt}", r))
        rows.append((f"vtkFlyingEdges3D ({vtk['backend']})", vtk))
        if ski:
            rows.append(("skimage (1 thread)", ski))
        print(f"{'tool':28s} {'total s':>8s} {'cpu s':>8s} {'classify':>8s} {'normals':>8s} {'triangles':>9s} "
              f"{'Mtri/s':>7s} {'triangles':>10s} {'peak MiB':>9s} {'peak/(vol+mesh)':>15s}")
        for name, r in rows:
            mesh = r.get("mesh_bytes", r["vertices"] * 24 + r["triangles"] * 12)
            st = lambda k: f"{r[k]:8.3f}" if k in r else f"{'-':>8s}"
            print(f"{name:28s} {r['total_s']:8.3f} {r['cpu_s']:8.3f} {st('classify_s')} {st('normals_s')} {st('triangles_s'):>9s} "
                  f"{r['triangles'] / r['total_s'] / 1e6:7.2f} {r['triangles']:10d} {mib(r['peak_bytes']):9.1f} "
                  f"{(vol_bytes + r['peak_bytes']) / (vol_bytes + mesh):15.2f}")  # peak is beyond the volume
        c, g = results.get("central"), results.get("goss:4:7")
        for flt, r in results.items():
            print(f"ratio isokit {flt} / vtkFlyingEdges3D wall time: {r['total_s'] / vtk['total_s']:.2f}, "
                  f"cpu time: {r['cpu_s'] / vtk['cpu_s']:.2f}"
                  + (f"; / skimage: {r['total_s'] / ski['total_s']:.3f}" if ski else ""))
        if c and g:
            print(f"ratio goss:4:7 / central total time: {g['total_s'] / c['total_s']:.2f}, "
                  f"normals stage: {g['normals_s'] / c['normals_s']:.2f}")


if __name__ == "__main__":
    main()
