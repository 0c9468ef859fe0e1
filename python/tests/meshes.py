"""Mesh measures the tests compare between isokit and scikit-image."""
import numpy as np


def area(verts, faces):
    a, b, c = (verts[faces[:, k]].astype(np.float64) for k in range(3))
    return 0.5 * np.linalg.norm(np.cross(b - a, c - a), axis=1).sum()


def signed_volume(verts, faces):
    """Divergence theorem: positive when faces are counter-clockwise seen from outside in a
    right-handed frame of the coordinates as given."""
    a, b, c = (verts[faces[:, k]].astype(np.float64) for k in range(3))
    return np.einsum("ij,ij->i", a, np.cross(b, c)).sum() / 6.0


def directed_edges(faces):
    f = faces.astype(np.int64)
    return np.concatenate([f[:, [0, 1]], f[:, [1, 2]], f[:, [2, 0]]])


def is_closed_and_oriented(faces):
    """Every edge has exactly two triangles that run along it in opposite directions."""
    d = directed_edges(faces)
    n = int(d.max()) + 1
    directed = d[:, 0] * n + d[:, 1]
    if np.unique(directed).size != directed.size:
        return False  # some directed edge twice: inconsistent orientation or non-manifold
    reverse = d[:, 1] * n + d[:, 0]
    return bool(np.isin(reverse, directed).all())


def angles_deg(a, b):
    a = a / np.linalg.norm(a, axis=1, keepdims=True)
    b = b / np.linalg.norm(b, axis=1, keepdims=True)
    return np.degrees(np.arccos(np.clip(np.einsum("ij,ij->i", a, b), -1.0, 1.0)))
