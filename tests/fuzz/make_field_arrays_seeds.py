#!/usr/bin/python3
"""Seeds of fuzz_field_arrays (tests/fuzz/corpus/field_arrays/), in the byte format that
fuzz_field_arrays.cpp describes: small valid meshes of every cell type (coordinates as int8 / 4),
with boundaries, velocities and points to sample. Run from this folder: ./make_field_arrays_seeds.py"""
import os
import struct

HERE = os.path.dirname(os.path.abspath(__file__))
OUT = os.path.join(HERE, "corpus", "field_arrays")


def i8(v):
    return struct.pack("b", int(round(v * 4)))


def seed(name, flags, nodes, cells, sets, velocity, points):
    b = bytes([flags, len(nodes)])
    for p in nodes:
        b += b"".join(i8(c) for c in p)
    b += bytes([len(cells)])
    for t, nd in cells:
        b += bytes([t, len(nd)]) + bytes(n & 0xFF for n in nd)
    b += bytes([len(sets)])
    for wall, faces in sets:
        b += bytes([wall, len(faces)])
        for t, nd in faces:
            b += bytes([t, len(nd)]) + bytes(n & 0xFF for n in nd)
    for v in velocity:
        b += b"".join(i8(c) for c in v)
    if flags & 4:
        b += b"".join(i8(1.0) for _ in nodes)
    for p in points:
        b += b"".join(i8(c) for c in p)
    with open(os.path.join(OUT, name), "wb") as f:
        f.write(b)


os.makedirs(OUT, exist_ok=True)
cube = [(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0), (0, 0, 1), (1, 0, 1), (1, 1, 1), (0, 1, 1)]
apex = [(0.5, 0.5, 1.8)]
floor = [(9, [0, 1, 2, 3])]
seed("hexahedron_with_floor", 1, cube, [(12, list(range(8)))], [(1, floor), (0, [(9, [4, 5, 6, 7])])],
     [(2, 0, 0)] * 8, [(0.5, 0.5, 0.5), (0.25, 0.75, 0.9), (2, 0.5, 0.5)])
seed("hexahedron_and_pyramid_freestream_density", 1 | 2 | 4, cube + apex,
     [(12, list(range(8))), (14, [4, 5, 6, 7, 8])], [(1, floor)], [(1, 0.5, 0)] * 9,
     [(0.5, 0.5, 1.2), (0.5, 0.5, 0.3), (0.5, 0.5, 3)])
seed("two_tetrahedra", 1, [(0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1), (1, 1, 1)],
     [(10, [0, 1, 2, 3]), (10, [1, 2, 3, 4])], [(1, [(5, [0, 1, 2])])], [(0, 0, -1)] * 5,
     [(0.2, 0.2, 0.2), (0.6, 0.6, 0.6)])
seed("wedge", 1, [(0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1), (1, 0, 1), (0, 1, 1)], [(13, [0, 1, 2, 3, 4, 5])],
     [(0, [(5, [0, 1, 2]), (9, [0, 1, 4, 3])])], [(3, 1, 0)] * 6, [(0.2, 0.2, 0.5)])
seed("quads_2d", 0, [(0, 0, 0), (1, 0, 0), (2, 0, 0), (0, 1, 0), (1, 1, 0), (2, 1, 0)],
     [(9, [0, 1, 4, 3]), (9, [1, 2, 5, 4])], [(1, [(3, [0, 1]), (3, [1, 2])]), (0, [(3, [2, 5])])],
     [(5, 0.5, 0)] * 6, [(0.5, 0.5, 0), (1.5, 0.25, 0), (3, 0.5, 0)])
seed("triangles_2d_inverted", 0, [(0, 0, 0), (1, 0, 0), (0, 1, 0), (1, 1, 0)],
     [(5, [0, 2, 1]), (5, [1, 2, 3])], [], [(1, 0, 0)] * 4, [(0.3, 0.3, 0)])
seed("node_out_of_range", 1, cube, [(12, [0, 1, 2, 3, 4, 5, 6, 90])], [], [(0, 0, 0)] * 8, [(0.5, 0.5, 0.5)])
