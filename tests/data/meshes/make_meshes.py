#!/usr/bin/python3
"""Writes the mesh reader test files in this folder (tests/io/mesh_readers_test.cpp reads them).

Needs gmsh (apt-get install gmsh) and python3-vtk9; run from anywhere: /usr/bin/python3 make_meshes.py

Two meshes, meshed by gmsh from the .geo files beside this script:
  mixed.geo     the box [0,3] x [0,1] x [0,1]: hexahedra, tetrahedra + pyramids, wedges; physical
                surfaces inlet (x = 0), outlet (x = 3), wall (the other four sides)
  square2d.geo  the rectangle [0,2] x [0,1]: quads and triangles; physical curves inlet, outlet, wall
and, on them, linear fields that the tests check at every node and cell:
  3D node fields  U = (1 + 2x + 3y - z, -0.5 + x - y + 4z, 2 - 3x + 0.5y + z), rho = 1.2 + 0.1x - 0.05y + 0.02z
  3D cell fields  Uc = U at the cell's node average, pc = 100 + x at the node average
  2D node field   U = (1 + 2x + 3y, -0.5 + x - y, 0), p = 3 - x + 2y

Written by the real tools: the gmsh files (.msh 4.1 ASCII and binary, 2.2, .su2, gmsh's .vtk) and
the VTK files (vtkXMLUnstructuredGridWriter, vtkUnstructuredGridWriter). The fields are appended
to the gmsh files by this script in gmsh's own $NodeData/$ElementData layout (gmsh's plugins
write $ElementNodeData only). SU2 restart CSVs and Tecplot files are written by this script in
the layout SU2 and FLUENT write.

Not written here: mixed.cgns (libcgns, through io/readers/cgns_writer.hpp: run
  build/tests/io_tests --gtest_filter=Cgns.DISABLED_WriteCommittedFile --gtest_also_run_disabled_tests
after this script), and the icetraj-probe checks probe_*.csv (tools/probe.cmake), whose expected
outputs are the linear field above at the points of probe_points.csv.
"""
import os
import struct
import subprocess
import sys
import tempfile

import vtk

HERE = os.path.dirname(os.path.abspath(__file__))


def U3(x, y, z):
    return (1 + 2 * x + 3 * y - z, -0.5 + x - y + 4 * z, 2 - 3 * x + 0.5 * y + z)


def rho3(x, y, z):
    return 1.2 + 0.1 * x - 0.05 * y + 0.02 * z


def U2(x, y):
    return (1 + 2 * x + 3 * y, -0.5 + x - y, 0.0)


def p2(x, y):
    return 3 - x + 2 * y


def gmsh(geo, dim, out, fmt, binary=False):
    cmd = ["gmsh", f"-{dim}", os.path.join(HERE, geo), "-format", fmt, "-o", out]
    if binary:
        cmd.insert(2, "-bin")
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)


def read_msh41(path):
    """Nodes {tag: (x, y, z)} and elements [(dim, type, tag, [node tags])] of an ASCII 4.1 file."""
    lines = open(path).read().split("\n")
    i = lines.index("$Nodes") + 1
    nblocks = int(lines[i].split()[0])
    i += 1
    nodes = {}
    for _ in range(nblocks):
        _, _, _, n = map(int, lines[i].split())
        tags = [int(lines[i + 1 + k]) for k in range(n)]
        for k in range(n):
            nodes[tags[k]] = tuple(float(v) for v in lines[i + 1 + n + k].split())
        i += 1 + 2 * n
    i = lines.index("$Elements") + 1
    nblocks = int(lines[i].split()[0])
    i += 1
    elements = []
    for _ in range(nblocks):
        dim, _, typ, n = map(int, lines[i].split())
        for k in range(n):
            v = list(map(int, lines[i + 1 + k].split()))
            elements.append((dim, typ, v[0], v[1:]))
        i += 1 + n
    return nodes, elements


def centroid(nodes, ids):
    return tuple(sum(nodes[t][c] for t in ids) / len(ids) for c in range(3))


def data_section(kind, name, ncomp, rows, binary=False):
    """A gmsh $NodeData / $ElementData section (bytes)."""
    head = f'${kind}\n1\n"{name}"\n1\n0\n3\n0\n{ncomp}\n{len(rows)}\n'.encode()
    if binary:
        body = b"".join(struct.pack("<i" + "d" * ncomp, tag, *vals) for tag, vals in rows) + b"\n"
    else:
        body = "".join(f"{tag} " + " ".join(repr(v) for v in vals) + "\n" for tag, vals in rows).encode()
    return head + body + f"$End{kind}\n".encode()


def gmsh_files(tmp):
    # 3D: 4.1 ASCII with node and element data, 4.1 binary with node data, 2.2 with node data.
    raw = os.path.join(tmp, "mixed41.msh")
    gmsh("mixed.geo", 3, raw, "msh41")
    nodes, elements = read_msh41(raw)
    node_rows_u = [(t, U3(*nodes[t])) for t in sorted(nodes)]
    node_rows_r = [(t, (rho3(*nodes[t]),)) for t in sorted(nodes)]
    vol = [e for e in elements if e[0] == 3]
    cell_rows = [(e[2], U3(*centroid(nodes, e[3]))) for e in vol]
    with open(os.path.join(HERE, "mixed.msh"), "wb") as f:
        f.write(open(raw, "rb").read())
        f.write(data_section("NodeData", "U", 3, node_rows_u))
        f.write(data_section("NodeData", "rho", 1, node_rows_r))
        f.write(data_section("ElementData", "Uc", 3, cell_rows))
    gmsh("mixed.geo", 3, os.path.join(tmp, "mixed_bin.msh"), "msh41", binary=True)
    with open(os.path.join(HERE, "mixed_binary.msh"), "wb") as f:
        f.write(open(os.path.join(tmp, "mixed_bin.msh"), "rb").read())
        f.write(data_section("NodeData", "U", 3, node_rows_u, binary=True))
    gmsh("mixed.geo", 3, os.path.join(tmp, "mixed22.msh"), "msh22")
    with open(os.path.join(HERE, "mixed_v22.msh"), "wb") as f:
        f.write(open(os.path.join(tmp, "mixed22.msh"), "rb").read())
        f.write(data_section("NodeData", "U", 3, node_rows_u))
    # gmsh's own legacy VTK: every element (volume and boundary faces) with CellEntityIds.
    gmsh("mixed.geo", 3, os.path.join(HERE, "mixed_gmsh.vtk"), "vtk")
    # SU2 from gmsh (markers from the physical surfaces), restart CSV of a compressible solver.
    gmsh("mixed.geo", 3, os.path.join(HERE, "mixed.su2"), "su2")
    pts = read_su2_points(os.path.join(HERE, "mixed.su2"))
    with open(os.path.join(HERE, "mixed.csv"), "w") as f:
        f.write('"PointID","x","y","z","Density","Momentum_x","Momentum_y","Momentum_z","Energy","Pressure"\n')
        for i, (x, y, z) in enumerate(pts):
            r = rho3(x, y, z)
            u = U3(x, y, z)
            vals = [x, y, z, r, r * u[0], r * u[1], r * u[2], 2.5e5, 1e5 + x]
            f.write(f"{i}," + ",".join(f"{v:.15e}" for v in vals) + "\n")

    # 2D: 4.1 ASCII with node data, SU2 with an incompressible restart.
    raw2 = os.path.join(tmp, "square41.msh")
    gmsh("square2d.geo", 2, raw2, "msh41")
    n2, e2 = read_msh41(raw2)
    with open(os.path.join(HERE, "square2d.msh"), "wb") as f:
        f.write(open(raw2, "rb").read())
        f.write(data_section("NodeData", "U", 3, [(t, U2(*n2[t][:2])) for t in sorted(n2)]))
        f.write(data_section("NodeData", "p", 1, [(t, (p2(*n2[t][:2]),)) for t in sorted(n2)]))
    gmsh("square2d.geo", 2, os.path.join(HERE, "square2d.su2"), "su2")
    pts2 = read_su2_points(os.path.join(HERE, "square2d.su2"))
    with open(os.path.join(HERE, "square2d.csv"), "w") as f:
        f.write('"PointID","x","y","Pressure","Velocity_x","Velocity_y","Nu_Tilde"\n')
        for i, (x, y, _) in enumerate(pts2):
            u = U2(x, y)
            f.write(f"{i}," + ",".join(f"{v:.15e}" for v in [x, y, p2(x, y), u[0], u[1], 1e-5]) + "\n")
    return (nodes, elements), (n2, e2)


def read_su2_points(path):
    lines = open(path).read().split("\n")
    dim = int(lines[0].split("=")[1])
    i = next(k for k, l in enumerate(lines) if l.startswith("NPOIN="))
    n = int(lines[i].split("=")[1].split()[0])
    pts = []
    for k in range(n):
        v = [float(s) for s in lines[i + 1 + k].split()[:dim]]
        pts.append((v[0], v[1], v[2] if dim == 3 else 0.0))
    return pts


def vtk_files():
    """The volume cells of gmsh's .vtk with fields, through VTK's own writers."""
    r = vtk.vtkUnstructuredGridReader()
    r.SetFileName(os.path.join(HERE, "mixed_gmsh.vtk"))
    r.Update()
    src = r.GetOutput()
    grid = vtk.vtkUnstructuredGrid()
    grid.SetPoints(src.GetPoints())
    grid.Allocate(src.GetNumberOfCells())
    for c in range(src.GetNumberOfCells()):
        cell = src.GetCell(c)
        if cell.GetCellDimension() == 3:
            grid.InsertNextCell(cell.GetCellType(), cell.GetPointIds())
    pd = grid.GetPointData()
    u = vtk.vtkDoubleArray()
    u.SetName("U")
    u.SetNumberOfComponents(3)
    rho = vtk.vtkFloatArray()  # float32, as many solvers write it
    rho.SetName("rho")
    for i in range(grid.GetNumberOfPoints()):
        x = grid.GetPoint(i)
        u.InsertNextTuple3(*U3(*x))
        rho.InsertNextValue(rho3(*x))
    pd.AddArray(u)
    pd.AddArray(rho)
    uc = vtk.vtkDoubleArray()
    uc.SetName("Uc")
    uc.SetNumberOfComponents(3)
    pc = vtk.vtkDoubleArray()
    pc.SetName("pc")
    for c in range(grid.GetNumberOfCells()):
        ids = grid.GetCell(c).GetPointIds()
        pts = [grid.GetPoint(ids.GetId(k)) for k in range(ids.GetNumberOfIds())]
        ctr = tuple(sum(p[k] for p in pts) / len(pts) for k in range(3))
        uc.InsertNextTuple3(*U3(*ctr))
        pc.InsertNextValue(100 + ctr[0])
    grid.GetCellData().AddArray(uc)
    grid.GetCellData().AddArray(pc)

    def xml(name, mode, compress=False, header64=False, encode=False, big=False, id32=False, block=None):
        w = vtk.vtkXMLUnstructuredGridWriter()
        w.SetFileName(os.path.join(HERE, name))
        w.SetInputData(grid)
        {"ascii": w.SetDataModeToAscii, "binary": w.SetDataModeToBinary, "appended": w.SetDataModeToAppended}[mode]()
        w.SetCompressorTypeToZLib() if compress else w.SetCompressorTypeToNone()
        w.SetHeaderTypeToUInt64() if header64 else w.SetHeaderTypeToUInt32()
        w.SetEncodeAppendedData(encode)
        w.SetByteOrderToBigEndian() if big else w.SetByteOrderToLittleEndian()
        w.SetIdTypeToInt32() if id32 else w.SetIdTypeToInt64()
        if block:
            w.SetBlockSize(block)
        assert w.Write() == 1

    xml("mixed_ascii.vtu", "ascii")
    xml("mixed_binary.vtu", "binary", id32=True)
    xml("mixed_binary_zlib64.vtu", "binary", compress=True, header64=True)
    xml("mixed_appended.vtu", "appended")
    xml("mixed_appended_zlib.vtu", "appended", compress=True, header64=True, block=512)
    xml("mixed_appended_base64.vtu", "appended", compress=True, encode=True)
    xml("mixed_bigendian.vtu", "appended", header64=True, big=True)

    def legacy(name, binary, version):
        w = vtk.vtkUnstructuredGridWriter()
        w.SetFileName(os.path.join(HERE, name))
        w.SetInputData(grid)
        w.SetFileTypeToBinary() if binary else w.SetFileTypeToASCII()
        w.SetFileVersion(version)
        assert w.Write() == 1

    legacy("mixed_ascii.vtk", False, 51)
    legacy("mixed_binary.vtk", True, 51)
    legacy("mixed_v42_binary.vtk", True, 42)


def square2d_vtu():
    """The 2D mesh with its boundary lines (CellEntityIds) as one compressed appended .vtu."""
    tmp = tempfile.mkdtemp()
    path = os.path.join(tmp, "square2d.vtk")
    gmsh("square2d.geo", 2, path, "vtk")
    r = vtk.vtkUnstructuredGridReader()
    r.SetFileName(path)
    r.Update()
    grid = r.GetOutput()
    u = vtk.vtkDoubleArray()
    u.SetName("U")
    u.SetNumberOfComponents(3)
    for i in range(grid.GetNumberOfPoints()):
        x = grid.GetPoint(i)
        u.InsertNextTuple3(*U2(x[0], x[1]))
    grid.GetPointData().AddArray(u)
    w = vtk.vtkXMLUnstructuredGridWriter()
    w.SetFileName(os.path.join(HERE, "square2d.vtu"))
    w.SetInputData(grid)
    w.SetDataModeToAppended()
    w.SetCompressorTypeToZLib()
    assert w.Write() == 1


# Brick node lists for FLUENT's degenerate bricks (Tecplot's documented conventions).
def as_brick(typ, v):
    if typ == 5:  # hexahedron
        return v
    if typ == 4:  # tetrahedron: N1 N2 N3 N3 N4 N4 N4 N4
        return [v[0], v[1], v[2], v[2], v[3], v[3], v[3], v[3]]
    if typ == 7:  # pyramid: N1 N2 N3 N4 N5 N5 N5 N5
        return [v[0], v[1], v[2], v[3], v[4], v[4], v[4], v[4]]
    if typ == 6:  # wedge: N1 N2 N3 N3 N4 N5 N6 N6
        return [v[0], v[1], v[2], v[2], v[3], v[4], v[5], v[5]]
    raise ValueError(typ)


def block_values(values, per_line=5):
    return "".join(" ".join(repr(v) for v in values[i:i + per_line]) + "\n" for i in range(0, len(values), per_line))


def tecplot_files(mesh3, mesh2):
    nodes, elements = mesh3
    tags = sorted(nodes)
    index = {t: i + 1 for i, t in enumerate(tags)}
    vol = [e for e in elements if e[0] == 3]
    # FLUENT style: one BLOCK zone per cell zone (cell-centred pressure), one FEQUADRILATERAL zone per
    # boundary zone with its own copy of the nodes (triangles as quads with a repeated last node).
    out = ['TITLE = "icetraj mixed test mesh (FLUENT layout)"\n',
           'VARIABLES = "X", "Y", "Z", "x-velocity", "y-velocity", "z-velocity", "density", "pressure"\n',
           f'ZONE T="fluid", N={len(tags)}, E={len(vol)}, ZONETYPE=FEBRICK\n',
           'DATAPACKING=BLOCK\nVARLOCATION=([8]=CELLCENTERED)\n']
    for k in range(3):
        out.append(block_values([nodes[t][k] for t in tags]))
    for k in range(3):
        out.append(block_values([U3(*nodes[t])[k] for t in tags]))
    out.append(block_values([rho3(*nodes[t]) for t in tags]))
    out.append(block_values([100 + centroid(nodes, e[3])[0] for e in vol]))
    for e in vol:
        out.append(" ".join(str(index[t]) for t in as_brick(e[1], e[3])) + "\n")
    # Boundary zones by physical name: entity -> physical tag from the .msh, faces by entity.
    names = {2: "inlet", 3: "outlet", 4: "wall"}
    faces = {n: [] for n in names.values()}
    phys = physical_of_surfaces(os.path.join(HERE, "mixed.msh"))
    for dim, typ, tag, v in elements:
        if dim == 2:
            faces[names[phys[tag]]].append(v)
    for name, fl in faces.items():
        used = sorted({t for f in fl for t in f})
        local = {t: i + 1 for i, t in enumerate(used)}
        out.append(f'ZONE T="{name}", N={len(used)}, E={len(fl)}, ZONETYPE=FEQUADRILATERAL\n')
        out.append('DATAPACKING=BLOCK\nVARLOCATION=([8]=CELLCENTERED)\n')
        for k in range(3):
            out.append(block_values([nodes[t][k] for t in used]))
        for k in range(3):
            out.append(block_values([U3(*nodes[t])[k] for t in used]))
        out.append(block_values([rho3(*nodes[t]) for t in used]))
        out.append(block_values([100.0] * len(fl)))
        for f in fl:
            q = f if len(f) == 4 else f + [f[2]]
            out.append(" ".join(str(local[t]) for t in q) + "\n")
    open(os.path.join(HERE, "mixed_fluent.dat"), "w").write("".join(out))

    # Old Tecplot: F=FEPOINT, ET=BRICK, unquoted variable names, one zone, no boundaries.
    out = ["TITLE = mixed\n", "VARIABLES = X, Y, Z, U, V, W\n",
           f"ZONE T=fluid, N={len(tags)}, E={len(vol)}, F=FEPOINT, ET=BRICK\n"]
    for t in tags:
        out.append(" ".join(repr(v) for v in nodes[t] + U3(*nodes[t])) + "\n")
    for e in vol:
        out.append(" ".join(str(index[t]) for t in as_brick(e[1], e[3])) + "\n")
    open(os.path.join(HERE, "mixed_fepoint.dat"), "w").write("".join(out))

    # 2D: FEQUADRILATERAL with triangles as degenerate quads, POINT packing, FELINESEG boundaries.
    n2, e2 = mesh2
    tags2 = sorted(n2)
    index2 = {t: i + 1 for i, t in enumerate(tags2)}
    cells = [e for e in e2 if e[0] == 2]
    out = ['VARIABLES = "X" "Y" "U" "V" "P"\n',
           f'ZONE T="fluid" NODES={len(tags2)} ELEMENTS={len(cells)} DATAPACKING=POINT ZONETYPE=FEQUADRILATERAL\n']
    for t in tags2:
        x, y = n2[t][:2]
        u = U2(x, y)
        out.append(" ".join(repr(v) for v in (x, y, u[0], u[1], p2(x, y))) + "\n")
    for e in cells:
        v = e[3] if len(e[3]) == 4 else e[3] + [e[3][2]]
        out.append(" ".join(str(index2[t]) for t in v) + "\n")
    phys = physical_of_curves(os.path.join(HERE, "square2d.msh"))
    names2 = {}
    for line in open(os.path.join(HERE, "square2d.msh")).read().split("$PhysicalNames\n")[1].split("$End")[0].split("\n")[1:]:
        if line.strip():
            d, t, nm = line.split()
            if d == "1":
                names2[int(t)] = nm.strip('"')
    segs = {}
    for dim, typ, tag, v in e2:
        if dim == 1:
            segs.setdefault(names2[phys[tag]], []).append(v)
    for name, sl in segs.items():
        used = sorted({t for s in sl for t in s})
        local = {t: i + 1 for i, t in enumerate(used)}
        out.append(f'ZONE T="{name}" N={len(used)} E={len(sl)} DATAPACKING=POINT ZONETYPE=FELINESEG\n')
        for t in used:
            x, y = n2[t][:2]
            u = U2(x, y)
            out.append(" ".join(repr(v) for v in (x, y, u[0], u[1], p2(x, y))) + "\n")
        for s in sl:
            out.append(" ".join(str(local[t]) for t in s) + "\n")
    open(os.path.join(HERE, "square2d.dat"), "w").write("".join(out))


def entity_physicals(path, dim):
    """{element tag: physical tag} for elements of dimension `dim` in an ASCII 4.1 file."""
    lines = open(path).read().split("\n")
    i = lines.index("$Entities") + 1
    counts = list(map(int, lines[i].split()))
    i += 1
    phys = {}
    for d in range(4):
        for _ in range(counts[d]):
            v = lines[i].split()
            i += 1
            if d == dim:
                k = 4 if d == 0 else 7
                n = int(v[k])
                phys[int(v[0])] = int(v[k + 1]) if n else None
    i = lines.index("$Elements") + 1
    nblocks = int(lines[i].split()[0])
    i += 1
    out = {}
    for _ in range(nblocks):
        d, ent, _, n = map(int, lines[i].split())
        for k in range(n):
            if d == dim:
                out[int(lines[i + 1 + k].split()[0])] = phys[ent]
        i += 1 + n
    return out


def physical_of_surfaces(path):
    return entity_physicals(path, 2)


def physical_of_curves(path):
    return entity_physicals(path, 1)


def main():
    with tempfile.TemporaryDirectory() as tmp:
        mesh3, mesh2 = gmsh_files(tmp)
    vtk_files()
    square2d_vtu()
    tecplot_files(mesh3, mesh2)
    for f in sorted(os.listdir(HERE)):
        size = os.path.getsize(os.path.join(HERE, f))
        print(f"{f:32s} {size:8d}")
        if size > 100_000:
            sys.exit(f"{f} is over 100 KB")


if __name__ == "__main__":
    main()
