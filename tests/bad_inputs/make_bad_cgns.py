#!/usr/bin/python3
"""Writes the broken CGNS files of tests/bad_inputs/meshes/ through libcgns (ctypes; cgsize_t is
int in Debian's libcgns 3.4). Each once crashed io/read_cgns.cpp or gave a wrong mesh; the
messages they must get are listed in make_bad_inputs.py. The files are committed; this script
documents how they were made and rewrites them: python3 make_bad_cgns.py
"""
import ctypes as C
import os

HERE = os.path.dirname(os.path.abspath(__file__))
L = C.CDLL("libcgns.so")
L.cg_get_error.restype = C.c_char_p
I = C.c_int
# enums of cgnslib.h (CGNS 3.4)
RealDouble = 4
Structured, Unstructured = 2, 3
QUAD_4, HEXA_8, MIXED = 7, 17, 20
Vertex, FaceCenter = 2, 4
PointRange = 4
BCWall = 20


def ok(rc, what):
    if rc != 0:
        raise SystemExit(what + ": " + L.cg_get_error().decode())


def arr(t, v):
    return (t * len(v))(*v)


def path(name):
    return os.path.join(HERE, "meshes", name).encode()


def open_base(name):
    fn, B = I(), I()
    ok(L.cg_open(path(name), 1, C.byref(fn)), "cg_open")  # CG_MODE_WRITE
    ok(L.cg_base_write(fn, b"Base", 3, 3, C.byref(B)), "cg_base_write")
    return fn, B


def box(fn, B, Z):
    for n, v in (("CoordinateX", [0, 1, 1, 0, 0, 1, 1, 0]), ("CoordinateY", [0, 0, 1, 1, 0, 0, 1, 1]),
                 ("CoordinateZ", [0, 0, 0, 0, 1, 1, 1, 1])):
        c = I()
        ok(L.cg_coord_write(fn, B, Z, RealDouble, n.encode(), arr(C.c_double, [float(a) for a in v]), C.byref(c)), "coord")


def hex_zone(fn, B):
    Z = I()
    ok(L.cg_zone_write(fn, B, b"Zone", arr(I, [8, 1, 0]), Unstructured, C.byref(Z)), "cg_zone_write")
    box(fn, B, Z)
    return Z


S = I()
# A structured zone: cg_zone_read writes 9 sizes, the reader had room for 3 (stack overwrite).
fn, B = open_base("cgns_structured_zone.cgns")
Z = I()
ok(L.cg_zone_write(fn, B, b"Zone", arr(I, [2, 2, 2, 1, 1, 1, 0, 0, 0]), Structured, C.byref(Z)), "cg_zone_write")
box(fn, B, Z)
ok(L.cg_close(fn), "close")

# A wall BC PointRange 1..2^31-1, by vertex and by face: expanded into ids before any was checked
# (an 8 GiB allocation).
for name, face in (("cgns_bc_huge_vertex_range.cgns", False), ("cgns_bc_huge_face_range.cgns", True)):
    fn, B = open_base(name)
    Z = hex_zone(fn, B)
    ok(L.cg_section_write(fn, B, Z, b"Hex", HEXA_8, 1, 1, 0, arr(I, [1, 2, 3, 4, 5, 6, 7, 8]), C.byref(S)), "section")
    ok(L.cg_section_write(fn, B, Z, b"Wall", QUAD_4, 2, 2, 0, arr(I, [1, 4, 3, 2]), C.byref(S)), "section")
    BC = I()
    ok(L.cg_boco_write(fn, B, Z, b"wall", BCWall, PointRange, 2, arr(I, [1, 2147483647]), C.byref(BC)), "boco")
    if face:
        ok(L.cg_boco_gridlocation_write(fn, B, Z, BC, FaceCenter), "boco location")
    ok(L.cg_close(fn), "close")

# A MIXED section whose second element type is 100000000 (patched in through cgio, since libcgns
# refuses to write it): the type's name was looked up out of bounds.
fn, B = open_base("cgns_mixed_bad_type.cgns")
Z = hex_zone(fn, B)
e = [HEXA_8, 1, 2, 3, 4, 5, 6, 7, 8, QUAD_4, 1, 2, 3, 4]
ok(L.cg_poly_section_write(fn, B, Z, b"Cells", MIXED, 1, 2, 0, arr(I, e), arr(I, [0, 9, 14]), C.byref(S)), "poly section")
ok(L.cg_close(fn), "close")
cg, root, node = I(), C.c_double(), C.c_double()
ok(L.cgio_open_file(path("cgns_mixed_bad_type.cgns"), 2, 0, C.byref(cg)), "cgio_open_file")  # CGIO_MODE_MODIFY
ok(L.cgio_get_root_id(cg, C.byref(root)), "cgio_get_root_id")
ok(L.cgio_get_node_id(cg, root, b"/Base/Zone/Cells/ElementConnectivity", C.byref(node)), "cgio_get_node_id")
e[9] = 100000000
ok(L.cgio_write_all_data(cg, node, arr(I, e)), "cgio_write_all_data")
ok(L.cgio_close_file(cg), "cgio_close_file")

# Two HEXA_8 sections both numbered 1..1: two coincident cells, no hull, and no error.
fn, B = open_base("cgns_overlapping_sections.cgns")
Z = hex_zone(fn, B)
for sname in (b"Hex", b"Hex2"):
    ok(L.cg_section_write(fn, B, Z, sname, HEXA_8, 1, 1, 0, arr(I, [1, 2, 3, 4, 5, 6, 7, 8]), C.byref(S)), "section")
ok(L.cg_section_write(fn, B, Z, b"wall", QUAD_4, 2, 2, 0, arr(I, [1, 4, 3, 2]), C.byref(S)), "section")
Sol = I()
ok(L.cg_sol_write(fn, B, Z, b"FlowSolution", Vertex, C.byref(Sol)), "cg_sol_write")
for n, val in ((b"VelocityX", 1.0), (b"VelocityY", 2.0), (b"VelocityZ", 3.0)):
    F = I()
    ok(L.cg_field_write(fn, B, Z, Sol, RealDouble, n, arr(C.c_double, [val] * 8), C.byref(F)), "cg_field_write")
ok(L.cg_close(fn), "close")
