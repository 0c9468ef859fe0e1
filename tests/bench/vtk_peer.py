"""The VTK peer the benchmarks measure isokit against, in one place: vtkFlyingEdges3D with VTK's own
normals over voxels held by numpy, the mesh arrays it returns packed as a binary PLY, and the clock
(wall and CPU time) every job is timed with. Imported by whole_job_vs_vtk.py and mc_vs_vtk_skimage.py.

Import it where the VTK job runs (the child process), before its clock starts: importing it loads
numpy and VTK, which is the interpreter's start-up, not the job.
"""
import time

import numpy as np
from vtkmodules.util import numpy_support
from vtkmodules.vtkCommonCore import vtkSMPTools
from vtkmodules.vtkCommonDataModel import vtkImageData
from vtkmodules.vtkFiltersCore import vtkFlyingEdges3D


def clock():
    """(wall, CPU of this process) in seconds: the two figures every job reports."""
    return time.perf_counter(), time.process_time()


def since(start):
    """Wall and CPU seconds since a clock() reading."""
    wall, cpu = clock()
    return wall - start[0], cpu - start[1]


def set_threads(threads):
    """VTK's SMP tools on `threads` threads; returns the backend's name (e.g. TBB)."""
    smp = vtkSMPTools()
    smp.Initialize(threads)
    return smp.GetBackend()


def image(voxels, dims, name=None):
    """A vtkImageData viewing the flat numpy array `voxels` (x fastest) of dims (nx, ny, nz), no copy:
    the caller keeps `voxels` alive as long as the image."""
    img = vtkImageData()
    img.SetDimensions(*dims)
    arr = numpy_support.numpy_to_vtk(voxels, deep=False)
    if name:
        arr.SetName(name)
    img.GetPointData().SetScalars(arr)
    return img


def flying_edges(img, iso):
    """A fresh vtkFlyingEdges3D on `img` at `iso` with normals on (gradients and scalars off), not run yet."""
    fe = vtkFlyingEdges3D()
    fe.SetInputData(img)
    fe.SetValue(0, iso)
    fe.ComputeNormalsOn()
    fe.ComputeGradientsOff()
    fe.ComputeScalarsOff()
    return fe


def write_ply(mesh, path):
    """Writes the vtkPolyData `mesh` (points, point normals, triangles) as a binary little-endian PLY,
    packed by numpy and written in one go (isokit's layout: x y z nx ny nz floats, uchar-counted uint
    faces). Returns (vertices, triangles)."""
    points = numpy_support.vtk_to_numpy(mesh.GetPoints().GetData()).astype("<f4", copy=False)
    normals = numpy_support.vtk_to_numpy(mesh.GetPointData().GetNormals()).astype("<f4", copy=False)
    conn = numpy_support.vtk_to_numpy(mesh.GetPolys().GetConnectivityArray()).astype("<u4", copy=False)
    nv, nt = len(points), len(conn) // 3
    vertex = np.empty(nv, dtype=[("p", "<f4", 3), ("n", "<f4", 3)])
    vertex["p"], vertex["n"] = points, normals
    face = np.empty(nt, dtype=[("c", "u1"), ("i", "<u4", 3)])
    face["c"], face["i"] = 3, conn.reshape(nt, 3)
    header = ("ply\nformat binary_little_endian 1.0\n"
              f"element vertex {nv}\nproperty float x\nproperty float y\nproperty float z\n"
              "property float nx\nproperty float ny\nproperty float nz\n"
              f"element face {nt}\nproperty list uchar uint vertex_indices\nend_header\n")
    with open(path, "wb") as f:
        f.write(header.encode())
        f.write(vertex.tobytes())
        f.write(face.tobytes())
    return nv, nt
