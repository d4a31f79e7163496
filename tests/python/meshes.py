"""Small meshes as arrays, for the Flowfield and Batch tests."""
import numpy as np


def box(n=3, size=1.0):
    """An n x n x n block of hexahedra over [0, size]^3 (VTK node order), and its z = 0 face as quads.
    Returns points (m^3 nodes, 3), types, offsets, connectivity, floor (types, offsets, connectivity)."""
    xs = np.linspace(0.0, size, n + 1)
    node = lambda i, j, k: (k * (n + 1) + j) * (n + 1) + i
    points = np.array([[x, y, z] for z in xs for y in xs for x in xs])
    cells = []
    for k in range(n):
        for j in range(n):
            for i in range(n):
                bottom = [node(i, j, k), node(i + 1, j, k), node(i + 1, j + 1, k), node(i, j + 1, k)]
                cells.append(bottom + [p + (n + 1) ** 2 for p in bottom])
    floor = [[node(i, j, 0), node(i, j + 1, 0), node(i + 1, j + 1, 0), node(i + 1, j, 0)]
             for j in range(n) for i in range(n)]
    conn = np.array(cells, dtype=np.int64).reshape(-1)
    return (points, np.full(len(cells), 12, dtype=np.int32), np.arange(0, 8 * len(cells) + 1, 8, dtype=np.int64), conn,
            (np.full(len(floor), 9, dtype=np.int32), np.arange(0, 4 * len(floor) + 1, 4, dtype=np.int64),
             np.array(floor, dtype=np.int64).reshape(-1)))


def linear_velocity(points):
    """A linear field, which the hexahedra's trilinear interpolation reproduces exactly."""
    x, y, z = points.T
    return np.ascontiguousarray(np.stack([1.0 + x, 2.0 * y, 0.5 - z], axis=1))
