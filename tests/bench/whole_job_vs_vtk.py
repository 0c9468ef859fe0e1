#!/usr/bin/python3
"""The whole job a user runs, isokit against VTK: read a volume file, extract the iso-surface with
normals, write a binary PLY. One session, the two tools alternating, REPEAT runs each; prints
medians and the ratio.

  isokit: `isokit extract FILE --iso V --gradient goss:4:7 -o OUT.ply --json`, a fresh process per
          run, timed from outside (wall time of the whole process: start-up, read, extract, write,
          exit) and from inside (the JSON's read_seconds, seconds, write_seconds, total_seconds,
          page_faults); peak memory is the child's ru_maxrss (VmHWM).
  VTK:    python3-vtk9 in a fresh process per run: numpy reads the raw voxels (byte-swapped to
          native order where the file is big-endian), vtkFlyingEdges3D with normals (VTK's own,
          central differences), the binary PLY packed by numpy and written in one go. Only the job
          is timed (read + extract + write inside the process, not the interpreter's start-up and
          imports), which favours VTK: the ratio is isokit's whole process over VTK's job alone.

Volumes: the torus (256x256x128 f32) and Marschner-Lobb 512^3 f32, written once into WORKDIR by
isokit's own sample generator (bench_marching_cubes --write, with a detached NRRD header beside the
raw voxels so isokit reads NRRD), and MRbrain (u16 big-endian, samples/data/MRbrain.nhdr). The
files are read once before timing so every run reads from the page cache.

  /usr/bin/python3 tests/bench/whole_job_vs_vtk.py BUILD_DIR [--repeat 7] [--threads 2]
      [--volumes torus,ml512,mrbrain] [--workdir /tmp/isokit-whole-job]
BUILD_DIR must hold isokit and tests/bench_marching_cubes (configure with
-DISOKIT_BUILD_BENCHMARKS=ON, build the targets isokit and bench_marching_cubes).
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time

SOURCE = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def write_nhdr(path, raw, dims, type_name, endian):
    with open(path, "w") as f:
        f.write("NRRD0004\n# written by tests/bench/whole_job_vs_vtk.py\n")
        f.write(f"type: {type_name}\ndimension: 3\nsizes: {dims[0]} {dims[1]} {dims[2]}\n")
        f.write(f"endian: {endian}\nencoding: raw\ndata file: {os.path.basename(raw)}\n")


def sample_volume(build, workdir, name, spec):
    raw = os.path.join(workdir, name + ".raw")
    nhdr = os.path.join(workdir, name + ".nhdr")
    bench = os.path.join(build, "tests", "bench_marching_cubes")
    info = json.loads(subprocess.run([bench, "--write", spec, raw], check=True, capture_output=True,
                                     text=True).stdout)
    dims = info["dims"]
    write_nhdr(nhdr, raw, dims, "float", "little")
    return {"name": name, "nhdr": nhdr, "raw": raw, "dims": dims, "dtype": "<f4", "iso": info["iso"]}


def volumes(args):
    out = []
    for v in args.volumes.split(","):
        if v == "torus":
            out.append(sample_volume(args.build, args.workdir, "torus", "sample:torus"))
        elif v == "ml512":
            out.append(sample_volume(args.build, args.workdir, "ml512", "sample:marschner-lobb:512x512x512"))
        elif v == "mrbrain":
            data = os.path.join(SOURCE, "samples", "data")
            out.append({"name": "mrbrain", "nhdr": os.path.join(data, "MRbrain.nhdr"),
                        "raw": os.path.join(data, "MRbrain_256x256x109_uint16be.raw"), "dims": [256, 256, 109],
                        "dtype": ">u2", "iso": 1600.0})
        else:
            sys.exit(f"unknown volume '{v}' (torus, ml512, mrbrain)")
    return out


def run_child(cmd):
    """Runs one job in a fresh process: its JSON, plus wall time, CPU time and peak memory (VmHWM)."""
    with tempfile.TemporaryFile("w+") as out, tempfile.TemporaryFile("w+") as err:
        t = time.perf_counter()
        p = subprocess.Popen(cmd, stdout=out, stderr=err, text=True)
        _, status, usage = os.wait4(p.pid, 0)  # reaped here, so the rusage is the child's own
        wall = time.perf_counter() - t
        out.seek(0)
        err.seek(0)
        if status != 0:
            sys.exit(f"failed: {' '.join(cmd)}\n{err.read()}")
        j = json.loads(out.read())
    j["process_seconds"] = wall
    j["cpu_seconds"] = usage.ru_utime + usage.ru_stime
    j["peak_bytes"] = usage.ru_maxrss * 1024
    return j


def isokit_run(isokit, vol, out_ply, threads):
    return run_child([isokit, "extract", vol["nhdr"], "--iso", repr(vol["iso"]), "--gradient", "goss:4:7", "-o",
                      out_ply, "--threads", str(threads), "--json", "--quiet"])


def vtk_child(path, dims, dtype, iso, threads, out_ply):
    """The VTK job inside one process; prints its timings as JSON."""
    import numpy as np
    import vtk_peer
    vtk_peer.set_threads(threads)
    start = vtk_peer.clock()
    vol = np.fromfile(path, dtype=dtype)
    if vol.dtype.byteorder == ">":
        vol = vol.astype(vol.dtype.newbyteorder("="))
    t1 = time.perf_counter()
    fe = vtk_peer.flying_edges(vtk_peer.image(vol, dims), iso)
    fe.Update()
    t2 = time.perf_counter()
    nv, nt = vtk_peer.write_ply(fe.GetOutput(), out_ply)
    total, cpu = vtk_peer.since(start)
    print(json.dumps({"read_seconds": t1 - start[0], "seconds": t2 - t1, "write_seconds": start[0] + total - t2,
                      "total_seconds": total, "cpu_seconds": cpu, "vertices": nv, "triangles": nt}))


def vtk_run(vol, out_ply, threads):
    return run_child(["/usr/bin/python3", os.path.abspath(__file__), "--vtk-child", vol["raw"],
                      ",".join(map(str, vol["dims"])), vol["dtype"], repr(vol["iso"]), str(threads), out_ply])


def median(runs, key):
    return statistics.median(r[key] for r in runs)


def main():
    if len(sys.argv) > 1 and sys.argv[1] == "--vtk-child":
        path, dims, dtype, iso, threads, out = sys.argv[2:8]
        return vtk_child(path, [int(x) for x in dims.split(",")], dtype, float(iso), int(threads), out)
    ap = argparse.ArgumentParser()
    ap.add_argument("build")
    ap.add_argument("--repeat", type=int, default=7)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--volumes", default="torus,ml512,mrbrain")
    ap.add_argument("--workdir", default="/tmp/isokit-whole-job")
    args = ap.parse_args()
    os.makedirs(args.workdir, exist_ok=True)
    isokit = os.path.join(args.build, "cli", "isokit")
    if not os.path.exists(isokit):
        isokit = os.path.join(args.build, "isokit")
    # Start-up alone: a process that parses its options and exits.
    startup = []
    for _ in range(args.repeat):
        t = time.perf_counter()
        subprocess.run([isokit, "--version"], check=True, capture_output=True)
        startup.append(time.perf_counter() - t)
    print(f"isokit start-up (isokit --version, whole process): median {statistics.median(startup) * 1e3:.1f} ms")
    print(f"machine load average {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores")
    for vol in volumes(args):
        for path in (vol["nhdr"], vol["raw"]):  # into the page cache
            with open(path, "rb") as f:
                while f.read(1 << 24):
                    pass
        file_bytes = os.path.getsize(vol["raw"])
        ours, theirs = [], []
        out_ply = os.path.join(args.workdir, vol["name"] + ".ply")
        vtk_ply = os.path.join(args.workdir, vol["name"] + "_vtk.ply")
        for _ in range(args.repeat):
            ours.append(isokit_run(isokit, vol, out_ply, args.threads))
            theirs.append(vtk_run(vol, vtk_ply, args.threads))
        ply_bytes = os.path.getsize(out_ply)
        mesh_bytes = 24 * ours[0]["vertices"] + 12 * ours[0]["triangles"]
        print(f"\n{vol['name']}: {vol['dims'][0]}x{vol['dims'][1]}x{vol['dims'][2]} {vol['dtype']}, "
              f"{file_bytes / 1e6:.1f} MB of voxels, iso {vol['iso']}, {args.threads} threads, "
              f"{args.repeat} runs each, medians")
        print(f"  isokit goss:4:7: process {median(ours, 'process_seconds'):.3f} s = read "
              f"{median(ours, 'read_seconds') * 1e3:.1f} ms + extract {median(ours, 'seconds'):.3f} s + write "
              f"{median(ours, 'write_seconds') * 1e3:.1f} ms (total_seconds {median(ours, 'total_seconds'):.3f}); "
              f"{ours[0]['triangles']} triangles, PLY {ply_bytes / 1e6:.1f} MB")
        print(f"    page faults {median(ours, 'page_faults'):.0f}; peak memory {median(ours, 'peak_bytes') / 2**20:.0f} "
              f"MiB = {median(ours, 'peak_bytes') / (file_bytes + mesh_bytes):.2f}x (volume file "
              f"{file_bytes / 2**20:.0f} MiB + mesh arrays {mesh_bytes / 2**20:.0f} MiB)")
        print(f"  VTK FlyingEdges3D (central normals): job {median(theirs, 'total_seconds'):.3f} s = read "
              f"{median(theirs, 'read_seconds') * 1e3:.1f} ms + extract {median(theirs, 'seconds'):.3f} s + write "
              f"{median(theirs, 'write_seconds') * 1e3:.1f} ms (process with imports "
              f"{median(theirs, 'process_seconds'):.3f} s); {theirs[0]['triangles']} triangles; peak memory "
              f"{median(theirs, 'peak_bytes') / 2**20:.0f} MiB")
        print(f"  ratio isokit process / VTK job: {median(ours, 'process_seconds') / median(theirs, 'total_seconds'):.2f}x"
              f"   (isokit total_seconds / VTK job: "
              f"{median(ours, 'total_seconds') / median(theirs, 'total_seconds'):.2f}x; CPU seconds, isokit's whole "
              f"process {median(ours, 'cpu_seconds'):.3f} / VTK's job {median(theirs, 'cpu_seconds'):.3f} = "
              f"{median(ours, 'cpu_seconds') / median(theirs, 'cpu_seconds'):.2f}x)")


if __name__ == "__main__":
    main()
