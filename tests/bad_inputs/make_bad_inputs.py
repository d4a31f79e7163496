#!/usr/bin/python3
"""Writes the bad-input corpus of tests/bad_inputs/ (issue 6): broken mesh files (meshes/, run
through icetraj-probe; expected message fragments in meshes/expect.txt), broken aero tables and
surfaces (data/), and case files (cases/*.yaml, run through icetraj-batch; their `# expect:`
lines as in tests/cli/bad/). The files are committed; this script documents how they were made
and rewrites them: python3 make_bad_inputs.py
"""
import os
import struct
import sys
import zlib

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "fuzz"))
import make_seeds as S  # noqa: E402

MESHES = {}   # name -> (bytes or str, [fragments])
DATA = {}     # name -> bytes or str
CASES = {}    # name -> (comment, [fragments], yaml body, extra header lines)


def mesh(name, content, *expect):
    MESHES[name] = (content, list(expect))


def replace_once(s, a, b):
    assert a in s, (a, s[:200])
    return s.replace(a, b, 1)


# ---- VTK legacy ----------------------------------------------------------------------------
vtk = S.vtk_ascii()
mesh("vtk_truncated.vtk", vtk[: vtk.index("CELLS") - 30], "vtk_truncated.vtk:", "POINTS")
mesh("vtk_node_index_out_of_range.vtk", replace_once(vtk, "8 0 1 2 3 4 5 6 7", "8 0 1 2 3 4 5 6 17"),
     "vtk_node_index_out_of_range.vtk", "node 17")
mesh("vtk_cells_count_too_large.vtk", replace_once(vtk, "CELLS 3 20", "CELLS 4 20"), "vtk_cells_count_too_large.vtk:")
mesh("vtk_nan_coordinate.vtk", replace_once(vtk, "\n0.5 0.5 1.5\n", "\n0.5 nan 1.5\n"),
     "vtk_nan_coordinate.vtk", "non-finite", "node 8")
mesh("vtk_inf_velocity.vtk", replace_once(vtk, "1.5 0.5 0.5\n", "inf 0.5 0.5\n"), "vtk_inf_velocity.vtk", "not finite")
mesh("vtk_unknown_cell_type.vtk", replace_once(vtk, "CELL_TYPES 3\n12\n", "CELL_TYPES 3\n42\n"), "vtk_unknown_cell_type.vtk", "42")
mesh("vtk_negative_point_count.vtk", replace_once(vtk, "POINTS 9 double", "POINTS -9 double"), "vtk_negative_point_count.vtk:", "POINTS")
mesh("vtk_huge_point_count.vtk", replace_once(vtk, "POINTS 9 double", "POINTS 90000000000 double"),
     "vtk_huge_point_count.vtk", "90000000000")
mesh("vtk_binary_truncated.vtk", S.vtk_binary()[:300], "vtk_binary_truncated.vtk")
mesh("vtk_empty.vtk", "", "vtk_empty.vtk")
# Two hexahedra side by side, the second one with its top and bottom swapped: inverted.
P2 = [(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0), (0, 0, 1), (1, 0, 1), (1, 1, 1), (0, 1, 1),
      (2, 0, 0), (2, 1, 0), (2, 0, 1), (2, 1, 1)]


def two_hex(second, z_flat=False):
    pts = [(x, y, 0 if z_flat and x == 2 else z) for x, y, z in P2]
    s = "# vtk DataFile Version 3.0\ntwo hexahedra\nASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS 12 double\n"
    s += "".join(S.fmt(p) + "\n" for p in pts)
    s += "CELLS 2 18\n8 0 1 2 3 4 5 6 7\n8 %s\nCELL_TYPES 2\n12\n12\n" % S.fmt(second)
    s += "POINT_DATA 12\nVECTORS U double\n" + "".join("1 0 0\n" for _ in pts)
    return s


mesh("vtk_inverted_cell.vtk", two_hex([5, 8, 9, 6, 1, 10, 11, 2][::1] and [5, 10, 11, 6, 1, 8, 9, 2]),
     "vtk_inverted_cell.vtk", "cell 1", "inverted")
mesh("vtk_zero_volume_cell.vtk", two_hex([1, 8, 9, 2, 5, 10, 11, 6], z_flat=True), "vtk_zero_volume_cell.vtk", "cell 1", "zero volume")
mesh("vtk_velocity_wrong_count.vtk", replace_once(vtk, "POINT_DATA 9\nVECTORS U double\n1 0 0.5\n", "POINT_DATA 9\nVECTORS U double\n"),
     "vtk_velocity_wrong_count.vtk:")

# ---- VTK XML ---------------------------------------------------------------------------------
vtu = S.vtu_ascii()
mesh("vtu_truncated_xml.vtu", vtu[: vtu.index("<Cells>") + 20], "vtu_truncated_xml.vtu")
mesh("vtu_offsets_decreasing.vtu", replace_once(vtu, ">8 13 17<", ">8 5 17<"), "vtu_offsets_decreasing.vtu", "offsets")
mesh("vtu_nan_point.vtu", replace_once(vtu, "0.5 0.5 1.5</DataArray></Points>", "0.5 0.5 nan</DataArray></Points>"),
     "vtu_nan_point.vtu", "node 8")
app = S.vtu_appended_raw()
mesh("vtu_appended_truncated.vtu", app[: len(app) - 120], "vtu_appended_truncated.vtu", "truncated")
mesh("vtu_wrong_number_of_points.vtu", replace_once(vtu, 'NumberOfPoints="9"', 'NumberOfPoints="12"'), "vtu_wrong_number_of_points.vtu")
mesh("vtu_not_unstructured.vtu", replace_once(vtu, 'type="UnstructuredGrid"', 'type="PolyData"'), "vtu_not_unstructured.vtu", "UnstructuredGrid")

# ---- Gmsh ------------------------------------------------------------------------------------
g22, g41 = S.gmsh22(), S.gmsh41()
mesh("msh_missing_endnodes.msh", g22[: g22.index("$EndNodes")], "msh_missing_endnodes.msh")
mesh("msh_unknown_node_tag.msh", replace_once(g22, "2 7 2 2 1 5 6 7 8 9", "2 7 2 2 1 5 6 7 8 42"), "msh_unknown_node_tag.msh", "42")
mesh("msh_bad_version.msh", replace_once(g22, "2.2 0 8", "5.0 0 8"), "msh_bad_version.msh:2", "5.0")
mesh("msh_nodedata_short.msh", g22[: g22.index("\n5 1 0 0.5") + 1] + "$EndNodeData\n", "msh_nodedata_short.msh")
mesh("msh41_element_count_wrong.msh", replace_once(g41, "$Elements\n3 3 1 3", "$Elements\n3 4 1 3"), "msh41_element_count_wrong.msh")

# ---- SU2 -------------------------------------------------------------------------------------
su2 = S.su2()
mesh("su2_nelem_too_large.su2", replace_once(su2, "NELEM= 2", "NELEM= 3"), "su2_nelem_too_large.su2:")
mesh("su2_node_out_of_range.su2", replace_once(su2, "14 4 5 6 7 8 1", "14 4 5 6 7 9 1"), "su2_node_out_of_range.su2", "9")
mesh("su2_unknown_element_type.su2", replace_once(su2, "14 4 5 6 7 8 1", "99 4 5 6 7 8 1"), "su2_unknown_element_type.su2:3", "99")
mesh("su2_ndime_4.su2", replace_once(su2, "NDIME= 3", "NDIME= 4"), "su2_ndime_4.su2:1", "NDIME")
mesh("su2_marker_elems_missing.su2", su2[: su2.index("9 0 3 7 4")], "su2_marker_elems_missing.su2")

# ---- Tecplot ---------------------------------------------------------------------------------
tec = S.tecplot_point()
mesh("tec_too_few_nodes.dat", replace_once(tec, "NODES=9 ELEMENTS=2 DATAPACKING=POINT ZONETYPE=FEBRICK",
                                           "NODES=11 ELEMENTS=2 DATAPACKING=POINT ZONETYPE=FEBRICK"), "tec_too_few_nodes.dat:")
mesh("tec_connectivity_out_of_range.dat", replace_once(tec, "\n1 2 3 4 5 6 7 8\n", "\n1 2 3 4 5 6 7 10\n"),
     "tec_connectivity_out_of_range.dat", "10")
mesh("tec_binary.plt", b"#!TDV112" + b"\x01\x00\x00\x00" * 16, "tec_binary.plt", "binary")
mesh("tec_ordered_zone.dat", 'VARIABLES = "X" "Y" "U" "V"\nZONE I=2, J=2, DATAPACKING=POINT\n0 0 1 0\n1 0 1 0\n0 1 1 0\n1 1 1 0\n',
     "tec_ordered_zone.dat", "ordered")
mesh("tec_nan_value.dat", replace_once(tec, "0.5 0.5 1.5 1.5 0.5 0.5", "0.5 0.5 1.5 NaN 0.5 0.5"), "tec_nan_value.dat")

# ---- CGNS and others -------------------------------------------------------------------------
mesh("cgns_not_hdf5.cgns", "this is not an HDF5 file\n", "cgns_not_hdf5.cgns")
with open(os.path.join(HERE, "..", "fuzz", "corpus", "cgns", "box.cgns"), "rb") as f:
    cg = f.read()
mesh("cgns_truncated.cgns", cg[:3000], "cgns_truncated.cgns")
mesh("mesh_unknown_extension.xyz", vtk, "mesh_unknown_extension.xyz", "extension")

# ---- found by a review of the readers (2026-12): each once crashed or gave a wrong mesh ------------
# A second $Elements (4.1): its elements were appended, two coincident hexahedra.
mesh('gmsh_elements_twice_v41.msh', '$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$PhysicalNames\n2\n2 1 "inlet"\n3 2 "fluid"\n$EndPhysicalNames\n$Entities\n0 0 1 1\n1 0 0 0 0 1 1 1 1 1 0\n1 0 0 0 1 1 1.5 1 2 1 1\n$EndEntities\n$Nodes\n1 9 1 9\n3 1 0 9\n1\n2\n3\n4\n5\n6\n7\n8\n9\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n0 0 1\n1 0 1\n1 1 1\n0 1 1\n0.5 0.5 1.5\n$EndNodes\n$Elements\n1 1 1 1\n3 1 5 1\n1 1 2 3 4 5 6 7 8\n$EndElements\n$Elements\n1 1 1 1\n3 1 5 1\n1 1 2 3 4 5 6 7 8\n$EndElements\n$NodeData\n1\n"U"\n1\n0.0\n3\n0\n3\n9\n1 1 0 0.5\n2 2 0 0.5\n3 2 1 0.5\n4 1 1 0.5\n5 1 0 0.5\n6 2 0 0.5\n7 2 1 0.5\n8 1 1 0.5\n9 1.5 0.5 0.5\n$EndNodeData\n',
     'gmsh_elements_twice_v41.msh:41', '$Elements given a second time (first on line 36; a mesh file has one)')
# A second $Nodes (2.2): appended while the tag map restarted, so elements got the first section's coordinates.
mesh('gmsh_nodes_twice_v22.msh', '$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n9\n1 0 0 0\n2 1 0 0\n3 1 1 0\n4 0 1 0\n5 0 0 1\n6 1 0 1\n7 1 1 1\n8 0 1 1\n9 0.5 0.5 1.5\n$EndNodes\n$Nodes\n9\n11 5 0 0\n12 6 0 0\n13 6 1 0\n14 5 1 0\n15 5 0 1\n16 6 0 1\n17 6 1 1\n18 5 1 1\n19 5.5 0.5 1.5\n$EndNodes\n$Elements\n2\n1 5 2 0 1 11 12 13 14 15 16 17 18\n2 7 2 0 1 15 16 17 18 19\n$EndElements\n$ElementData\n1\n"U"\n1\n0.0\n3\n0\n3\n2\n1 1 2 3\n2 1 2 3\n$EndElementData\n',
     'gmsh_nodes_twice_v22.msh:16', '$Nodes given a second time (first on line 4; a mesh file has one)')
# The same in 4.1.
mesh('gmsh_nodes_twice_v41.msh', '$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$Nodes\n1 9 1 9\n3 1 0 9\n1\n2\n3\n4\n5\n6\n7\n8\n9\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n0 0 1\n1 0 1\n1 1 1\n0 1 1\n0.5 0.5 1.5\n$EndNodes\n$Nodes\n1 9 11 19\n3 1 0 9\n11\n12\n13\n14\n15\n16\n17\n18\n19\n5 0 0\n6 0 0\n6 1 0\n5 1 0\n5 0 1\n6 0 1\n6 1 1\n5 1 1\n5.5 0.5 1.5\n$EndNodes\n$Elements\n1 1 1 1\n3 1 5 1\n1 11 12 13 14 15 16 17 18\n$EndElements\n$ElementData\n1\n"U"\n1\n0.0\n3\n0\n3\n1\n1 1 2 3\n$EndElementData\n',
     'gmsh_nodes_twice_v41.msh:26', '$Nodes given a second time (first on line 4; a mesh file has one)')
# CONNECTIVITYSHAREZONE with a zone of more nodes: the shared node numbers indexed past this zone's nodes (heap overflow).
mesh('tec_connshare_fewer_nodes.dat', 'VARIABLES = "X" "Y" "U" "V"\nZONE T="a" NODES=4 ELEMENTS=2 DATAPACKING=POINT ZONETYPE=FETRIANGLE\n0 0 1 0\n1 0 1 0\n1 1 1 0\n0 1 1 0\n1 2 3\n1 3 4\nZONE T="b" NODES=3 ELEMENTS=2 DATAPACKING=POINT ZONETYPE=FETRIANGLE CONNECTIVITYSHAREZONE=1\n5 0 1 0\n6 0 1 0\n6 1 1 0\n',
     'tec_connshare_fewer_nodes.dat:9', "zone 'b': CONNECTIVITYSHAREZONE with zone 'a' of another type, node")
# CONNECTIVITYSHAREZONE with E=2^40 and a cell-centred variable: allocated before E was compared (bad_alloc).
mesh('tec_connshare_huge_E.dat', 'VARIABLES = "X" "Y" "U" "V" "P"\nZONE T="a" NODES=4 ELEMENTS=2 DATAPACKING=BLOCK ZONETYPE=FETRIANGLE VARLOCATION=([5]=CELLCENTERED)\n0 1 1 0\n0 0 1 1\n1 1 1 1\n0 0 0 0\n7 7\n1 2 3\n1 3 4\nZONE T="b" NODES=4 ELEMENTS=1099511627776 DATAPACKING=BLOCK ZONETYPE=FETRIANGLE CONNECTIVITYSHAREZONE=1 VARLOCATION=([5]=CELLCENTERED)\n0 1 1 0\n0 0 1 1\n1 1 1 1\n0 0 0 0\n1099511627776*7\n',
     'tec_connshare_huge_E.dat:10', "zone 'b': CONNECTIVITYSHAREZONE with zone 'a' of another type, node")
# A second VARIABLES= list was appended to the first.
mesh('tec_variables_twice.dat', 'VARIABLES = "X" "Y"\nVARIABLES = "U" "V"\nZONE T="a" NODES=4 ELEMENTS=2 DATAPACKING=POINT ZONETYPE=FETRIANGLE\n0 0 1 0\n1 0 1 0\n1 1 1 0\n0 1 1 0\n1 2 3\n1 3 4\n',
     'tec_variables_twice.dat:2', 'VARIABLES given a second time (a file has one list of variables)')
# A boundary zone with E=1 and N=0: node 1 was accepted and read an empty node table (segfault).
mesh('tec_zero_nodes.dat', 'VARIABLES = "X" "Y" "U" "V"\nZONE T="fluid" NODES=4 ELEMENTS=2 DATAPACKING=POINT ZONETYPE=FETRIANGLE\n0 0 1 0\n1 0 1 0\n1 1 1 0\n0 1 1 0\n1 2 3\n1 3 4\nZONE T="wall" NODES=0 ELEMENTS=1 DATAPACKING=POINT ZONETYPE=FELINESEG\n1 1\n',
     'tec_zero_nodes.dat:9', "zone 'wall': E=1 elements but N=0 nodes")
# The same in a volume zone.
mesh('tec_zero_nodes_volume.dat', 'VARIABLES = "X" "Y" "U" "V"\nZONE T="fluid" NODES=0 ELEMENTS=1 DATAPACKING=POINT ZONETYPE=FETRIANGLE\n1 1 1\n',
     'tec_zero_nodes_volume.dat:2', "zone 'fluid': E=1 elements but N=0 nodes")
# CellEntityIds of 1e300: converted to int64 out of range (undefined behaviour).
mesh('vtu_cellentityids_huge.vtu', '<?xml version="1.0"?>\n<VTKFile type="UnstructuredGrid" version="0.1" byte_order="LittleEndian">\n<UnstructuredGrid><Piece NumberOfPoints="4" NumberOfCells="1">\n<PointData><DataArray type="Float64" Name="U" NumberOfComponents="3" format="ascii">1 0 0 1 0 0 1 0 0 1 0 0</DataArray></PointData>\n<CellData><DataArray type="Float64" Name="CellEntityIds" format="ascii">1e300</DataArray></CellData>\n<Points><DataArray type="Float64" NumberOfComponents="3" format="ascii">0 0 0 1 0 0 0 1 0 0 0 1</DataArray></Points>\n<Cells><DataArray type="Int64" Name="connectivity" format="ascii">0 1 2 3</DataArray>\n<DataArray type="Int64" Name="offsets" format="ascii">4</DataArray>\n<DataArray type="UInt8" Name="types" format="ascii">10</DataArray></Cells>\n</Piece></UnstructuredGrid></VTKFile>\n',
     'vtu_cellentityids_huge.vtu:3', "CellData 'CellEntityIds': value 0 is 1e+300, expected an integer")
# Two PointData arrays named U in one piece were concatenated.
mesh('vtu_dup_pointdata_one_piece.vtu', '<?xml version="1.0"?>\n<VTKFile type="UnstructuredGrid" version="0.1" byte_order="LittleEndian">\n<UnstructuredGrid>\n<Piece NumberOfPoints="4" NumberOfCells="1">\n<PointData>\n<DataArray type="Float64" Name="U" NumberOfComponents="3" format="ascii">1 0 0 1 0 0 1 0 0 1 0 0</DataArray>\n<DataArray type="Float64" Name="U" NumberOfComponents="3" format="ascii">9 9 9 9 9 9 9 9 9 9 9 9</DataArray>\n</PointData>\n<Points><DataArray type="Float64" NumberOfComponents="3" format="ascii">0 0 0 1 0 0 0 1 0 0 0 1</DataArray></Points>\n<Cells><DataArray type="Int64" Name="connectivity" format="ascii">0 1 2 3</DataArray>\n<DataArray type="Int64" Name="offsets" format="ascii">4</DataArray>\n<DataArray type="UInt8" Name="types" format="ascii">10</DataArray></Cells>\n</Piece>\n\n</UnstructuredGrid></VTKFile>\n',
     'vtu_dup_pointdata_one_piece.vtu:7', "PointData DataArray 'U' given a second time in the Piece (first on")
# The same with two pieces, where the sizes then matched: piece 1 got piece 0's second array.
mesh('vtu_dup_pointdata_two_pieces.vtu', '<?xml version="1.0"?>\n<VTKFile type="UnstructuredGrid" version="0.1" byte_order="LittleEndian">\n<UnstructuredGrid>\n<Piece NumberOfPoints="4" NumberOfCells="1">\n<PointData>\n<DataArray type="Float64" Name="U" NumberOfComponents="3" format="ascii">1 0 0 1 0 0 1 0 0 1 0 0</DataArray>\n<DataArray type="Float64" Name="U" NumberOfComponents="3" format="ascii">9 9 9 9 9 9 9 9 9 9 9 9</DataArray>\n</PointData>\n<Points><DataArray type="Float64" NumberOfComponents="3" format="ascii">0 0 0 1 0 0 0 1 0 0 0 1</DataArray></Points>\n<Cells><DataArray type="Int64" Name="connectivity" format="ascii">0 1 2 3</DataArray>\n<DataArray type="Int64" Name="offsets" format="ascii">4</DataArray>\n<DataArray type="UInt8" Name="types" format="ascii">10</DataArray></Cells>\n</Piece>\n<Piece NumberOfPoints="4" NumberOfCells="1">\n<Points><DataArray type="Float64" NumberOfComponents="3" format="ascii">5 0 0 6 0 0 5 1 0 5 0 1</DataArray></Points>\n<Cells><DataArray type="Int64" Name="connectivity" format="ascii">0 1 2 3</DataArray>\n<DataArray type="Int64" Name="offsets" format="ascii">4</DataArray>\n<DataArray type="UInt8" Name="types" format="ascii">10</DataArray></Cells>\n</Piece>\n</UnstructuredGrid></VTKFile>\n',
     'vtu_dup_pointdata_two_pieces.vtu:7', "PointData DataArray 'U' given a second time in the Piece (first on")
# Float64 connectivity of 1e300: converted to int64 out of range (undefined behaviour).
mesh('vtu_float_connectivity.vtu', '<?xml version="1.0"?>\n<VTKFile type="UnstructuredGrid" version="0.1" byte_order="LittleEndian">\n<UnstructuredGrid><Piece NumberOfPoints="4" NumberOfCells="1">\n<Points><DataArray type="Float64" NumberOfComponents="3" format="ascii">0 0 0 1 0 0 0 1 0 0 0 1</DataArray></Points>\n<Cells><DataArray type="Float64" Name="connectivity" format="binary">IAAAAA==AAAAAAAAAAAAAAAAAADwPwAAAAAAAABAnHUAiDzkN34=</DataArray>\n<DataArray type="Int64" Name="offsets" format="ascii">4</DataArray>\n<DataArray type="UInt8" Name="types" format="ascii">10</DataArray></Cells>\n</Piece></UnstructuredGrid></VTKFile>\n',
     'vtu_float_connectivity.vtu:5', 'Cells connectivity: value 3 is 1e+300, expected an integer')
# Float64 connectivity 3.9 was truncated to node 3.
mesh('vtu_float_connectivity_frac.vtu', '<?xml version="1.0"?>\n<VTKFile type="UnstructuredGrid" version="0.1" byte_order="LittleEndian">\n<UnstructuredGrid><Piece NumberOfPoints="4" NumberOfCells="1">\n<Points><DataArray type="Float64" NumberOfComponents="3" format="ascii">0 0 0 1 0 0 0 1 0 0 0 1</DataArray></Points>\n<Cells><DataArray type="Float64" Name="connectivity" format="binary">IAAAAA==AAAAAAAAAAAAAAAAAADwPwAAAAAAAABAMzMzMzMzD0A=</DataArray>\n<DataArray type="Int64" Name="offsets" format="ascii">4</DataArray>\n<DataArray type="UInt8" Name="types" format="ascii">10</DataArray></Cells>\n</Piece></UnstructuredGrid></VTKFile>\n',
     'vtu_float_connectivity_frac.vtu:5', 'Cells connectivity: value 3 is 3.9, expected an integer')
# A second connectivity array replaced the first.
mesh('vtu_two_connectivity.vtu', '<?xml version="1.0"?>\n<VTKFile type="UnstructuredGrid" version="0.1" byte_order="LittleEndian">\n<UnstructuredGrid><Piece NumberOfPoints="4" NumberOfCells="1">\n<PointData><DataArray type="Float64" Name="U" NumberOfComponents="3" format="ascii">1 0 0 1 0 0 1 0 0 1 0 0</DataArray></PointData>\n<Points><DataArray type="Float64" NumberOfComponents="3" format="ascii">0 0 0 1 0 0 0 1 0 0 0 1</DataArray></Points>\n<Cells><DataArray type="Int64" Name="connectivity" format="ascii">0 1 2 3</DataArray>\n<DataArray type="Int64" Name="connectivity" format="ascii">0 1 3 2</DataArray>\n<DataArray type="Int64" Name="offsets" format="ascii">4</DataArray>\n<DataArray type="UInt8" Name="types" format="ascii">10</DataArray></Cells>\n</Piece></UnstructuredGrid></VTKFile>\n',
     'vtu_two_connectivity.vtu:7', "Cells DataArray 'connectivity' given a second time in the Piece")
# A second Points array was ignored.
mesh('vtu_two_points.vtu', '<?xml version="1.0"?>\n<VTKFile type="UnstructuredGrid" version="0.1" byte_order="LittleEndian">\n<UnstructuredGrid><Piece NumberOfPoints="4" NumberOfCells="1">\n<PointData><DataArray type="Float64" Name="U" NumberOfComponents="3" format="ascii">1 0 0 1 0 0 1 0 0 1 0 0</DataArray></PointData>\n<Points><DataArray type="Float64" NumberOfComponents="3" format="ascii">0 0 0 1 0 0 0 1 0 0 0 1</DataArray><DataArray type="Float64" NumberOfComponents="3" format="ascii">5 0 0 6 0 0 5 1 0 5 0 1</DataArray></Points>\n<Cells><DataArray type="Int64" Name="connectivity" format="ascii">0 1 2 3</DataArray>\n<DataArray type="Int64" Name="offsets" format="ascii">4</DataArray>\n<DataArray type="UInt8" Name="types" format="ascii">10</DataArray></Cells>\n</Piece></UnstructuredGrid></VTKFile>\n',
     'vtu_two_points.vtu:5', 'a second Points DataArray in the Piece (first on line 5)')
# A zlib header of 3 blocks of 2^63 bytes: (blocks - 1) * block size wrapped around 2^64 to 96, so a
# 96-byte buffer received a block decompressed to 1024 bytes (heap overflow).
_z = zlib.compress(b"A" * 1024, 0)
mesh("vtu_zlib_block_size_wraps.vtu",
     ('<?xml version="1.0"?>\n<VTKFile type="UnstructuredGrid" version="0.1" byte_order="LittleEndian" header_type="UInt64" '
         'compressor="vtkZLibDataCompressor">\n<UnstructuredGrid><Piece NumberOfPoints="4" NumberOfCells="1">\n'
         '<Points><DataArray type="Float64" NumberOfComponents="3" format="appended" offset="0"/></Points>\n'
         '<Cells><DataArray type="Int64" Name="connectivity" format="ascii">0 1 2 3</DataArray>\n'
         '<DataArray type="Int64" Name="offsets" format="ascii">4</DataArray>\n'
         '<DataArray type="UInt8" Name="types" format="ascii">10</DataArray></Cells>\n'
         '</Piece></UnstructuredGrid>\n').encode() + b'<AppendedData encoding="raw">\n_' +
     struct.pack("<QQQ", 3, 2 ** 63, 96) + struct.pack("<QQQ", len(_z), len(_z), len(_z)) + _z * 3 +
     b"\n</AppendedData>\n</VTKFile>\n",
     "vtu_zlib_block_size_wraps.vtu: byte", "claims 3 blocks of 9223372036854775808 bytes", "corrupt header")
# LZ4 and LZMA blocks (ParaView's vtkLZ4DataCompressor, vtkLZMADataCompressor): a tetrahedron's 96
# bytes of points whose block does not decompress to them (LZ4: the block one byte short, as LZ4
# has no checksum; LZMA: an .xz stream with a byte of its data changed, caught by its CRC32), and a
# compressor that is not read.
import ctypes  # noqa: E402
import lzma  # noqa: E402


def _compressed_tet(name, block):
    return (('<?xml version="1.0"?>\n<VTKFile type="UnstructuredGrid" version="0.1" byte_order="LittleEndian" header_type="UInt64" '
             'compressor="%s">\n<UnstructuredGrid><Piece NumberOfPoints="4" NumberOfCells="1">\n'
             '<Points><DataArray type="Float64" NumberOfComponents="3" format="appended" offset="0"/></Points>\n'
             '<Cells><DataArray type="Int64" Name="connectivity" format="ascii">0 1 2 3</DataArray>\n'
             '<DataArray type="Int64" Name="offsets" format="ascii">4</DataArray>\n'
             '<DataArray type="UInt8" Name="types" format="ascii">10</DataArray></Cells>\n'
             '</Piece></UnstructuredGrid>\n' % name).encode() + b'<AppendedData encoding="raw">\n_' +
            struct.pack("<QQQQ", 1, 96, 96, len(block)) + block + b"\n</AppendedData>\n</VTKFile>\n")


_tet = struct.pack("<12d", 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1)
_lz4lib = ctypes.CDLL("liblz4.so.1")
_buf = ctypes.create_string_buffer(256)
_lz4 = _buf.raw[:_lz4lib.LZ4_compress_default(_tet, _buf, len(_tet), 256)]
mesh("vtu_lz4_block_short.vtu", _compressed_tet("vtkLZ4DataCompressor", _lz4[:-1]),
     "vtu_lz4_block_short.vtu: byte", "Points: LZ4 block 0 of 1 does not decompress to 96 bytes (corrupt data)")
_xz = bytearray(lzma.compress(_tet, format=lzma.FORMAT_XZ, check=lzma.CHECK_CRC32, preset=5))
_xz[len(_xz) // 2] ^= 0x10
mesh("vtu_lzma_block_corrupt.vtu", _compressed_tet("vtkLZMADataCompressor", bytes(_xz)),
     "vtu_lzma_block_corrupt.vtu: byte", "Points: LZMA block 0 of 1 does not decompress to 96 bytes (corrupt data)")
mesh("vtu_unknown_compressor.vtu", _compressed_tet("vtkZstdDataCompressor", _lz4),
     "vtu_unknown_compressor.vtu:2", 'compressor "vtkZstdDataCompressor" is not read', "vtkLZMADataCompressor")
# Block headers that claim more than the array holds (io/readers/read_vtu.cpp checks them before it
# allocates). The tetrahedron's 96 bytes of points as one valid .xz block whose header claims
# 16384 x the file size (121 KB -> 1.98 GB, under the old cap of max_ratio x the file size): the
# reader zero-filled 1.98 GB and decoded the block (1.95 GB resident, 6 s) before "corrupt data".
def lzma_claims_huge(size):
    """The file of `size` bytes, its one block claiming 16384 x size."""
    head = _compressed_tet("vtkLZMADataCompressor", b"")
    cut = head.index(b'<AppendedData encoding="raw">\n_') + 31
    xz = lzma.compress(_tet, format=lzma.FORMAT_XZ, check=lzma.CHECK_CRC32, preset=5)
    claim = 16384 * size
    return (head[:cut] + struct.pack("<QQQQ", 1, claim, claim, len(xz)) + xz + b"\0" * (size - len(head) - len(xz)) +
            head[cut + 32:])


mesh("vtu_lzma_header_claims_huge.vtu", lzma_claims_huge(121000),
     "vtu_lzma_header_claims_huge.vtu: byte", "Points: the LZMA header claims 1982464000 bytes (1 block of 1982464000)",
     "expected 96 (12 Float64 values", "corrupt header")
# A zlib header (UInt32) of 100000 blocks: their sizes alone would be 400 KB of a 1 KB file.
mesh("vtu_zlib_block_count_too_large.vtu",
     _compressed_tet("vtkZLibDataCompressor", b"\0" * 12).replace(b'header_type="UInt64"', b'header_type="UInt32"').replace(
         struct.pack("<QQQQ", 1, 96, 96, 12), struct.pack("<IIII", 100000, 96, 96, 12)),
     "vtu_zlib_block_count_too_large.vtu: byte", "Points: the zlib header claims 100000 blocks",
     "their sizes alone need 100000 x 4 bytes", "corrupt header")
# CGNS (binary, written through libcgns by make_bad_cgns.py; committed, not rewritten here):
for _n, _e in [("cgns_mixed_bad_type.cgns", ["cgns_mixed_bad_type.cgns", "element 2: element type 100000000 is not a CGNS element type"]),
               ("cgns_structured_zone.cgns", ["cgns_structured_zone.cgns", "structured zones are not read"]),
               ("cgns_bc_huge_face_range.cgns", ["cgns_bc_huge_face_range.cgns", "ZoneBC/wall", "element range 1..2147483647 is outside"]),
               ("cgns_bc_huge_vertex_range.cgns", ["cgns_bc_huge_vertex_range.cgns", "ZoneBC/wall", "vertex range 1..2147483647 is outside"]),
               ("cgns_overlapping_sections.cgns", ["cgns_overlapping_sections.cgns", "element number 1 is in two element sections"])]:
    with open(os.path.join(HERE, "meshes", _n), "rb") as f:
        mesh(_n, f.read(), *_e)

# ---- found by a second review (2026-12) --------------------------------------------------------
# CELL_DATA 0 before CELL_TYPES passed the count check (no types yet), and the fields were indexed per cell (segfault).
mesh('vtk_celldata_first.vtk', '# vtk DataFile Version 3.0\nt\nASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS 4 double\n0 0 0 1 0 0 0 1 0 0 0 1\nCELL_DATA 0\nSCALARS p double 1\nLOOKUP_TABLE default\nCELLS 2 9\n4 0 1 2 3\n3 0 1 2\nCELL_TYPES 2\n10\n5\nPOINT_DATA 4\nVECTORS U double\n1 0 0 1 0 0 1 0 0 1 0 0\n',
     'vtk_celldata_first.vtk:7', 'CELL_DATA before CELL_TYPES (expected the cell types first)')
# A FIELD string array of 2^20 x 2^40 lines looped on the end of the file (hang).
mesh('vtk_field_string_hang.vtk', '# vtk DataFile Version 3.0\nt\nASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS 4 double\n0 0 0 1 0 0 0 1 0 0 0 1\nCELLS 2 9\n4 0 1 2 3\n3 0 1 2\nCELL_TYPES 2\n10\n5\nFIELD FieldData 1\nnames 1048576 1099511627776 string\nabc\nPOINT_DATA 4\nVECTORS U double\n1 0 0 1 0 0 1 0 0 1 0 0\n',
     'vtk_field_string_hang.vtk:15', 'the file is too short for 1099511627776 strings of FIELD array')
# BINARY double CONNECTIVITY 3.9 was truncated to node 3 (1e300 and nan: undefined casts).
mesh('vtk51_bin_conn_frac.vtk', b'# vtk DataFile Version 5.1\nt\nBINARY\nDATASET UNSTRUCTURED_GRID\nPOINTS 4 double\n\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00?\xf0\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00?\xf0\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00?\xf0\x00\x00\x00\x00\x00\x00\nCELLS 3 7\nOFFSETS double\n\x00\x00\x00\x00\x00\x00\x00\x00@\x10\x00\x00\x00\x00\x00\x00@\x1c\x00\x00\x00\x00\x00\x00\nCONNECTIVITY double\n\x00\x00\x00\x00\x00\x00\x00\x00?\xf0\x00\x00\x00\x00\x00\x00@\x00\x00\x00\x00\x00\x00\x00@\x0f333333\x00\x00\x00\x00\x00\x00\x00\x00?\xf0\x00\x00\x00\x00\x00\x00@\x00\x00\x00\x00\x00\x00\x00\nCELL_TYPES 2\n\x00\x00\x00\n\x00\x00\x00\x05\nPOINT_DATA 4\nVECTORS U double\n?\xf0\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00?\xf0\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00?\xf0\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00?\xf0\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\n',
     'vtk51_bin_conn_frac.vtk: byte', 'CONNECTIVITY: value 3 is 3.9, expected an integer')
# BINARY double OFFSETS with a nan.
mesh('vtk51_bin_offsets_nan.vtk', b'# vtk DataFile Version 5.1\nt\nBINARY\nDATASET UNSTRUCTURED_GRID\nPOINTS 4 double\n\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00?\xf0\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00?\xf0\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00?\xf0\x00\x00\x00\x00\x00\x00\nCELLS 3 7\nOFFSETS double\n\x00\x00\x00\x00\x00\x00\x00\x00\x7f\xf8\x00\x00\x00\x00\x00\x00@\x1c\x00\x00\x00\x00\x00\x00\nCONNECTIVITY vtktypeint64\n\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x01\x00\x00\x00\x00\x00\x00\x00\x02\x00\x00\x00\x00\x00\x00\x00\x03\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x01\x00\x00\x00\x00\x00\x00\x00\x02\nCELL_TYPES 2\n\x00\x00\x00\n\x00\x00\x00\x05\nPOINT_DATA 4\nVECTORS U double\n?\xf0\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00?\xf0\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00?\xf0\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00?\xf0\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\n',
     'vtk51_bin_offsets_nan.vtk: byte', 'OFFSETS: value 1 is nan, expected an integer')
# CellEntityIds of 1e300 (an undefined cast to a boundary label).
mesh('vtk_entityids_huge.vtk', '# vtk DataFile Version 3.0\nt\nASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS 4 double\n0 0 0 1 0 0 0 1 0 0 0 1\nCELLS 2 9\n4 0 1 2 3\n3 0 1 2\nCELL_TYPES 2\n10\n5\nCELL_DATA 2\nSCALARS CellEntityIds double 1\nLOOKUP_TABLE default\n0 1e300\nPOINT_DATA 4\nVECTORS U double\n1 0 0 1 0 0 1 0 0 1 0 0\n',
     'vtk_entityids_huge.vtk:14', "CELL_DATA 'CellEntityIds': value 1 is 1e+300, expected an integer")
# CellEntityIds 3.9 became boundary 3.
mesh('vtk_entityids_frac.vtk', '# vtk DataFile Version 3.0\nt\nASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS 4 double\n0 0 0 1 0 0 0 1 0 0 0 1\nCELLS 2 9\n4 0 1 2 3\n3 0 1 2\nCELL_TYPES 2\n10\n5\nCELL_DATA 2\nSCALARS CellEntityIds double 1\nLOOKUP_TABLE default\n0 3.9\nPOINT_DATA 4\nVECTORS U double\n1 0 0 1 0 0 1 0 0 1 0 0\n',
     'vtk_entityids_frac.vtk:14', "CELL_DATA 'CellEntityIds': value 1 is 3.9, expected an integer")
# Cell type 2^32 + 10 was read as a tetrahedron.
mesh('vtk_type_wrap.vtk', '# vtk DataFile Version 3.0\nt\nASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS 4 double\n0 0 0 1 0 0 0 1 0 0 0 1\nCELLS 2 9\n4 0 1 2 3\n3 0 1 2\nCELL_TYPES 2\n4294967306\n5\nPOINT_DATA 4\nVECTORS U double\n1 0 0 1 0 0 1 0 0 1 0 0\n',
     'vtk_type_wrap.vtk:11', 'cell 0: type 4294967306 is not a VTK cell type')
# A second VECTORS U replaced the first.
mesh('vtk_dup_scalars.vtk', '# vtk DataFile Version 3.0\nt\nASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS 4 double\n0 0 0 1 0 0 0 1 0 0 0 1\nCELLS 2 9\n4 0 1 2 3\n3 0 1 2\nCELL_TYPES 2\n10\n5\nPOINT_DATA 4\nVECTORS U double\n1 0 0 1 0 0 1 0 0 1 0 0\nVECTORS U double\n5 0 0 5 0 0 5 0 0 5 0 0\n',
     'vtk_dup_scalars.vtk:16', "POINT_DATA array 'U' given a second time (first on line 14)")
# A second POINT_DATA block's U replaced the first.
mesh('vtk_pointdata_twice.vtk', '# vtk DataFile Version 3.0\nt\nASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS 4 double\n0 0 0 1 0 0 0 1 0 0 0 1\nCELLS 2 9\n4 0 1 2 3\n3 0 1 2\nCELL_TYPES 2\n10\n5\nPOINT_DATA 4\nVECTORS U double\n1 0 0 1 0 0 1 0 0 1 0 0\nPOINT_DATA 4\nVECTORS U double\n5 0 0 5 0 0 5 0 0 5 0 0\n',
     'vtk_pointdata_twice.vtk:17', "POINT_DATA array 'U' given a second time (first on line 14)")
# A FIELD array named U replaced VECTORS U.
mesh('vtk_field_replaces.vtk', '# vtk DataFile Version 3.0\nt\nASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS 4 double\n0 0 0 1 0 0 0 1 0 0 0 1\nCELLS 2 9\n4 0 1 2 3\n3 0 1 2\nCELL_TYPES 2\n10\n5\nPOINT_DATA 4\nVECTORS U double\n1 0 0 1 0 0 1 0 0 1 0 0\nFIELD FieldData 1\nU 3 4 double\n5 0 0 5 0 0 5 0 0 5 0 0\n',
     'vtk_field_replaces.vtk:17', "POINT_DATA array 'U' given a second time (first on line 14)")
# NDIME= 4294967299 became 3.
mesh('su2_ndime_wraps.su2', 'NDIME= 4294967299\nNELEM= 1\n10 0 1 2 3 0\nNPOIN= 4\n0 0 0 0\n1 0 0 1\n0 1 0 2\n0 0 1 3\nNMARK= 1\nMARKER_TAG= wall\nMARKER_ELEMS= 1\n5 0 1 2\n',
     'su2_ndime_wraps.su2:1', "expected NDIME= 2 or 3, got '4294967299'")
# Element type 4294967306 was read as a tetrahedron.
mesh('su2_element_type_wraps.su2', 'NDIME= 3\nNELEM= 1\n4294967306 0 1 2 3 0\nNPOIN= 4\n0 0 0 0\n1 0 0 1\n0 1 0 2\n0 0 1 3\nNMARK= 1\nMARKER_TAG= wall\nMARKER_ELEMS= 1\n5 0 1 2\n',
     'su2_element_type_wraps.su2:3', 'element 0: element type 4294967306 is not an SU2 type (expected 3')
# A 3D point of two coordinates took its z from the next line.
mesh('su2_point_two_coordinates.su2', 'NDIME= 3\nNELEM= 1\n10 0 1 2 3 0\nNPOIN= 4\n0 0 0 0\n1 0\n0 1 0 2\n0 0 1 3\nNMARK= 1\nMARKER_TAG= wall\nMARKER_ELEMS= 1\n5 0 1 2\n',
     'su2_point_two_coordinates.su2:6', 'point 1: expected 3 coordinates, got 2')
# The same on the last point: the error named the NMARK= line.
mesh('su2_last_point_short.su2', 'NDIME= 3\nNELEM= 1\n10 0 1 2 3 0\nNPOIN= 4\n0 0 0 0\n1 0 0 1\n0 1 0 2\n0 0\nNMARK= 1\nMARKER_TAG= wall\nMARKER_ELEMS= 1\n5 0 1 2\n',
     'su2_last_point_short.su2:8', 'point 3: expected 3 coordinates, got 2')
# Physical group 5 named twice: the wall became far field.
mesh('msh_physical_name_twice.msh', '$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$PhysicalNames\n3\n2 5 "wall"\n2 5 "farfield"\n3 1 "fluid"\n$EndPhysicalNames\n$Entities\n0 0 1 1\n1 0 0 0 1 1 0 1 5 0\n1 0 0 0 1 1 1 1 1 0\n$EndEntities\n$Nodes\n1 4 1 4\n3 1 0 4\n1\n2\n3\n4\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n$EndNodes\n$Elements\n2 2 1 2\n2 1 2 1\n2 1 2 3\n3 1 4 1\n1 1 2 3 4\n$EndElements\n$NodeData\n1\n"U"\n1\n0.0\n3\n0\n3\n4\n1 1 0 0\n2 1 0 0\n3 1 0 0\n4 1 0 0\n$EndNodeData\n',
     'msh_physical_name_twice.msh:7', 'physical group 5 of dimension 2 named a second time ("farfield",')
# A 2.2 element type 2^32 + 4 (a tetrahedron) and a physical tag 2^32 + 5 (named as 5).
mesh('msh_tags_wrap.msh', '$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$PhysicalNames\n2\n2 4294967301 "wall"\n3 1 "fluid"\n$EndPhysicalNames\n$Nodes\n4\n1 0 0 0\n2 1 0 0\n3 0 1 0\n4 0 0 1\n$EndNodes\n$Elements\n2\n1 4294967300 2 1 1 1 2 3 4\n2 2 2 5 1 1 2 3\n$EndElements\n$NodeData\n1\n"U"\n1\n0.0\n3\n0\n3\n4\n1 1 0 0\n2 1 0 0\n3 1 0 0\n4 1 0 0\n$EndNodeData\n',
     'msh_tags_wrap.msh:6', 'expected the tag of physical name 1 in 0..2147483647, got 4294967301')
for _n, _e in [("cgns_mixed_offsets_reuse.cgns", ["cgns_mixed_offsets_reuse.cgns", "element 2: MIXED offset 0, expected 9"]),
               ("cgns_sol_pointlist.cgns", ["cgns_sol_pointlist.cgns", "FlowSolution on a PointList or PointRange is not read"]),
               ("cgns_sol_pointrange.cgns", ["cgns_sol_pointrange.cgns", "FlowSolution on a PointList or PointRange is not read"]),
               ("cgns_two_bases.cgns", ["cgns_two_bases.cgns", "2 CGNSBase_t nodes: one base is read"]),
               ("cgns_mixed_huge_range.cgns", ["cgns_mixed_huge_range.cgns", "Cells", "2147483647 cells"])]:
    with open(os.path.join(HERE, "meshes", _n), "rb") as f:
        mesh(_n, f.read(), *_e)

# 1000 variables of 100,000 nodes in 16 KB (count*value repeats): 1e8 values, 2.2 GiB, which the
# memory check ignored (bad_alloc, or an out-of-memory kill); refused under a 1 GiB limit by the
# test bad_input_memory_limit_fields.
DATA["tec_many_variables.dat"] = (
    'VARIABLES = "X" "Y" ' + " ".join("V%d" % i for i in range(998)) + "\n" +
    'ZONE T="a" NODES=100000 ELEMENTS=1 DATAPACKING=BLOCK ZONETYPE=FETRIANGLE\n' + "100000*0\n" * 1000 + "1 2 3\n")

# ---- aero tables and surfaces (data/), used by the cases below --------------------------------
a1 = S.aero1d()
DATA["aero_nan.csv"] = replace_once(a1, "\n0,", "\n0,nan,")
DATA["aero_nan.csv"] = a1.replace("\n0,0.0000,", "\n0,nan,", 1)
DATA["aero_duplicate_alpha.csv"] = a1.replace("\n30,", "\n0,", 1)
lines = a1.strip("\n").split("\n")
DATA["aero_unsorted.csv"] = "\n".join(lines[:5] + [lines[6], lines[5]] + lines[7:]) + "\n"
DATA["aero_alpha_out_of_range.csv"] = a1.replace("\n180,", "\n400,", 1)
DATA["aero_inf.csv"] = "\n".join(",".join([l.split(",")[0], "inf"] + l.split(",")[2:]) if l.startswith("90,") else l
                                  for l in a1.split("\n"))
DATA["aero_short_row.csv"] = a1.replace("\n60,", "\n60,1.0\n", 1).replace("\n60,1.0\n", "\n60,1.0\n#", 1)
a6 = S.aero6()
DATA["aero6_missing_cn.csv"] = a6.replace(",Cn\n", "\n", 1)
DATA["aero6_beta_out_of_range.csv"] = a6.replace("\n0,90,", "\n0,120,", 1)
DATA["aero6_duplicate_point.csv"] = a6.replace("\n45,0,", "\n0,0,", 1)
DATA["stl_truncated_binary.stl"] = S.stl_binary()[:200]
DATA["stl_nan_vertex.stl"] = S.stl_ascii().replace("vertex 1 0 0", "vertex 1 nan 0", 1)
DATA["obj_index_out_of_range.obj"] = S.obj().replace("f 2 3 4", "f 2 3 7")
DATA["obj_inconsistent_orientation.obj"] = S.obj().replace("f 2 3 4", "f 2 4 3")
DATA["obj_two_vertex_face.obj"] = S.obj().replace("f 2 3 4", "f 2 3")
DATA["box.vtk"] = vtk
DATA["box_nan.vtk"] = replace_once(vtk, "1.5 0.5 0.5\n", "nan 0.5 0.5\n")

# ---- case files ------------------------------------------------------------------------------
PLATE = """schema: 1
name: bad input corpus (tests/bad_inputs)
units: us
model: 3dof
atmosphere:
  pressure_altitude: 15000 ft
  temperature: -9 degC
flowfield:
  type: uniform
  velocity: [220 kt, 0, 0]
gravity: [0, -32.174, 0]
fragment:
  shape: square_plate
  length: 5.13 in
  thickness: 1.44 in
aero:
  model: flat_plate_empirical
  damping: 0.0166 lbf*ft*s
release:
  position: [-0.3 ft, 0.4 ft, 0]
  orientation: 145.63 deg
integration:
  dt: 1e-4 s
  t_max: 1 s
stop:
  plane: {axis: x, at: 15 ft}
output:
  dir: out/bad_inputs
  trajectories: 1
  plots: false
"""

MESHCASE = """schema: 1
name: bad input corpus, mesh flowfield (tests/bad_inputs)
units: si
model: 4dof
atmosphere:
  pressure_altitude: 0 m
flowfield:
  type: mesh
  file: ../data/box.vtk
  velocity: U
  outside: stop
gravity: [0, 0, 0]
fragment:
  shape: box
  length: 0.02 m
  breadth: 0.02 m
  thickness: 0.02 m
aero:
  model: sphere_drag
  drag_coefficient: 1.0
release:
  position: [0.2 m, 0.5 m, 0.5 m]
  orientation: 0 deg
integration:
  dt: 1e-3 s
  t_max: 1 s
stop:
  plane: {axis: x, at: 0.9 m}
output:
  dir: out/bad_inputs_mesh
  trajectories: 1
  plots: false
"""


def case(name, comment, expect, body, extra=()):
    CASES[name] = (comment, list(expect), body, list(extra))


def aero_table_case(name, table, model, comment, expect):
    model_block = "aero:\n  model: %s\n  table: ../data/%s\n  damping: 0.0166 lbf*ft*s\n" % (model, table)
    body = PLATE.replace("aero:\n  model: flat_plate_empirical\n  damping: 0.0166 lbf*ft*s\n", model_block)
    if model == "table6":
        body = body.replace("model: 3dof", "model: 6dof").replace("  orientation: 145.63 deg\n", "")
        body = body.replace("damping: 0.0166 lbf*ft*s", "damping: 0.0166 lbf*ft*s")
    case(name, comment, ["aero.table"] + expect + [name + ".yaml"], body)


aero_table_case("aero_table_nan", "aero_nan.csv", "table", "A CL value that is NaN.", ["aero_nan.csv:9", "CL is not finite"])
aero_table_case("aero_table_inf", "aero_inf.csv", "table", "A CL value that is +Inf.", ["aero_inf.csv:12", "CL is not finite"])
aero_table_case("aero_table_duplicate_alpha", "aero_duplicate_alpha.csv", "table", "Two rows at alpha = 0.", ["aero_duplicate_alpha.csv:10", "duplicate alpha_deg 0"])
aero_table_case("aero_table_unsorted", "aero_unsorted.csv", "table", "Rows out of alpha order.", ["aero_unsorted.csv:7", "not increasing"])
aero_table_case("aero_table_alpha_out_of_range", "aero_alpha_out_of_range.csv", "table", "alpha = 400 deg in a one-period table.", ["aero_alpha_out_of_range.csv:15", "more than 360 deg"])
aero_table_case("aero_table_short_row", "aero_short_row.csv", "table", "A row with two of five columns.", ["aero_short_row.csv:11", "expected 5 fields, got 2"])
aero_table_case("aero_table6_missing_column", "aero6_missing_cn.csv", "table6", "A table6 without its Cn column.", ["aero6_missing_cn.csv:1", "missing column Cn"])
aero_table_case("aero_table6_beta_out_of_range", "aero6_beta_out_of_range.csv", "table6", "beta = 120 deg in a folded table6.", ["aero6_beta_out_of_range.csv:4", "(0, 120) deg lies outside"])
aero_table_case("aero_table6_duplicate_point", "aero6_duplicate_point.csv", "table6", "The point (0, 0) twice.", ["aero6_duplicate_point.csv:5", "duplicate point"])


def surface_case(name, surface, comment, expect):
    body = PLATE.replace("  shape: square_plate\n  length: 5.13 in\n  thickness: 1.44 in\n",
                         "  shape: mesh\n  file: ../data/%s\n  scale: 1 in\n" % surface)
    case(name, comment, ["fragment.file"] + expect + [name + ".yaml"], body)


surface_case("surface_stl_truncated", "stl_truncated_binary.stl", "A binary STL cut short.", ["stl_truncated_binary.stl: byte 184", "truncated binary STL"])
surface_case("surface_stl_nan_vertex", "stl_nan_vertex.stl", "An ASCII STL vertex with a NaN coordinate.", ["stl_nan_vertex.stl:6", "finite number"])
surface_case("surface_obj_index_out_of_range", "obj_index_out_of_range.obj", "An OBJ face that names vertex 7 of 4.", ["obj_index_out_of_range.obj:9", "vertex index 7"])
surface_case("surface_obj_inconsistent_orientation", "obj_inconsistent_orientation.obj", "An OBJ face turned the wrong way.", ["obj_inconsistent_orientation.obj", "inconsistently oriented"])
surface_case("surface_obj_two_vertex_face", "obj_two_vertex_face.obj", "An OBJ face of two vertices.", ["obj_two_vertex_face.obj:9", "at least 3 vertices"])

case("negative_density", "A negative fragment density.", ["fragment.density", "negative_density.yaml:"],
     PLATE.replace("  thickness: 1.44 in\n", "  thickness: 1.44 in\n  density: -917 kg/m^3\n"))
case("zero_density", "A zero fragment density.", ["fragment.density", "zero_density.yaml:"],
     PLATE.replace("  thickness: 1.44 in\n", "  thickness: 1.44 in\n  density: 0 kg/m^3\n"))
case("box_negative_breadth", "A box with a negative breadth.", ["fragment.breadth", "box_negative_breadth.yaml:"],
     PLATE.replace("  shape: square_plate\n", "  shape: box\n  breadth: -2 in\n"))
case("nan_length", "A fragment length that is NaN (YAML .nan).", ["fragment.length", "nan_length.yaml:"],
     PLATE.replace("length: 5.13 in", "length: .nan"))
case("inf_velocity", "A release velocity that is infinite (YAML .inf).", ["release.velocity", "inf_velocity.yaml:"],
     PLATE.replace("  orientation: 145.63 deg\n", "  orientation: 145.63 deg\n  velocity: [.inf, 0, 0]\n"))
case("nan_dt_text", "integration.dt given as the text \"nan s\".", ["integration.dt", "nan_dt_text.yaml:"],
     PLATE.replace("dt: 1e-4 s", "dt: nan s"))
case("dt_in_metres", "A time step given as a length.", ["integration.dt", "dt_in_metres.yaml:"],
     PLATE.replace("dt: 1e-4 s", "dt: 1e-4 m"))
case("velocity_in_kg", "A flow velocity given as a mass.", ["flowfield.velocity", "velocity_in_kg.yaml:"],
     PLATE.replace("velocity: [220 kt, 0, 0]", "velocity: [220 kg, 0, 0]"))
case("damping_wrong_dimension", "A damping in lbf*ft (a moment, not a damping).", ["aero.damping", "damping_wrong_dimension.yaml:"],
     PLATE.replace("damping: 0.0166 lbf*ft*s", "damping: 0.0166 lbf*ft"))
case("unit_bad_power", "A unit with a malformed power.", ["fragment.thickness", "unit_bad_power.yaml:"],
     PLATE.replace("thickness: 1.44 in", "thickness: 1.44 in^x"))
case("unknown_key_nested", "An unknown key inside release.", ["release.spin", "unknown_key_nested.yaml:"],
     PLATE.replace("  orientation: 145.63 deg\n", "  orientation: 145.63 deg\n  spin: 3\n"))
case("unknown_top_level_key", "An unknown top-level key.", ["colour", "unknown_top_level_key.yaml:"], PLATE + "colour: blue\n")
case("rectangle_target_off_plane", "A rectangle target 2 ft behind the stop plane.",
     ["target \"plate_zone\"", "off the stop plane", "rectangle_target_off_plane.yaml:"],
     PLATE.replace("output:\n", "targets:\n  - name: plate_zone\n    rectangle: {center: [17 ft, 3 ft, 0], size: [2 ft, 2 ft]}\noutput:\n"))
case("output_dir_under_a_file", "An output folder below /dev/null, which is not a folder.", ["/dev/null/icetraj"],
     PLATE.replace("dir: out/bad_inputs", "dir: /dev/null/icetraj"), ["# no-out"])
case("samples_negative", "monte_carlo.samples < 0.", ["monte_carlo.samples", "samples_negative.yaml:"],
     PLATE + "monte_carlo:\n  samples: -10\n  seed: 1\n  vary:\n    aero.lift_factor: {uniform: [0.9, 1.1]}\n")
case("vary_normal_negative_sd", "A normal distribution with a negative standard deviation.",
     ["fragment.length", "vary_normal_negative_sd.yaml:"],
     PLATE + "monte_carlo:\n  samples: 10\n  seed: 1\n  vary:\n    fragment.length: {normal: [5 in, -1 in]}\n")
case("euler_angle_in_metres", "A 6dof release pitch angle given as a length.", ["release.orientation", "euler_angle_in_metres.yaml:"],
     PLATE.replace("model: 3dof", "model: 6dof").replace("aero:\n  model: flat_plate_empirical", "aero:\n  model: flat_plate_6dof")
     .replace("orientation: 145.63 deg", "orientation: {euler: [0, 40 m, 0]}"))
case("angle_not_a_number", "A release angle that is not a number.", ["release.orientation", "angle_not_a_number.yaml:"],
     PLATE.replace("orientation: 145.63 deg", "orientation: ninety deg"))
case("temperature_wrong_dimension", "An atmosphere temperature given in Pa.", ["atmosphere.temperature", "temperature_wrong_dimension.yaml:"],
     PLATE.replace("temperature: -9 degC", "temperature: 101325 Pa"))

# Damage criteria (targets[].criteria, issue 18); the criterion is line 31 of the body.
CRITERIA = PLATE.replace("output:\n", "targets:\n  - name: engine_inlet\n    circle: {center: [15 ft, 3.5 ft, 0], diameter: 2.5 ft}\n"
                         "    criteria:\n      - {name: damaging, %s}\noutput:\n")
case("criterion_wrong_dimension", "A criterion whose kinetic energy is given in grams.",
     ["targets[0].criteria[0].kinetic_energy", "expected an energy", "\"100 g\" (a mass)", "criterion_wrong_dimension.yaml:36"],
     CRITERIA % 'kinetic_energy: ">= 100 g"')
case("criterion_unknown_quantity", "A criterion on a quantity icetraj does not know.",
     ["targets[0].criteria[0].energy", "unknown key", "kinetic_energy, mass, momentum, speed", "criterion_unknown_quantity.yaml:36"],
     CRITERIA % 'energy: ">= 40 J"')
case("criterion_bad_operator", "A criterion with an operator that is not one of >=, >, <=, <.",
     ["targets[0].criteria[0].mass", "op one of >=, >, <=, <", "criterion_bad_operator.yaml:35"],
     CRITERIA % 'mass: "=> 100 g"')
case("criterion_no_condition", "A criterion with a name and no condition.",
     ["targets[0].criteria[0]", "has no condition", "criterion_no_condition.yaml:35"],
     CRITERIA.replace("{name: damaging, %s}", "{name: damaging}"))
case("stop_when_unknown_criterion", "monte_carlo.stop_when names a criterion the target does not have.",
     ["monte_carlo.stop_when.criterion", "no criterion named \"harmful\"", "its criteria: damaging", "stop_when_unknown_criterion.yaml:"],
     (CRITERIA % 'mass: ">= 100 g"') + "monte_carlo:\n  samples: 100\n  stop_when: {target: engine_inlet, criterion: harmful, ci_halfwidth: 0.01}\n")

case("mesh_release_outside", "The release point lies outside the mesh (the box [0, 1]^3 with a pyramid on top).",
     ["release.position", "outside the flowfield mesh", "box.vtk", "mesh_release_outside.yaml"],
     MESHCASE.replace("position: [0.2 m, 0.5 m, 0.5 m]", "position: [-3 m, 0.5 m, 0.5 m]"))
case("mesh_file_nan_velocity", "A mesh whose velocity field has a NaN.", ["flowfield", "box_nan.vtk:37", "finite", "'nan'", "mesh_file_nan_velocity.yaml"],
     MESHCASE.replace("file: ../data/box.vtk", "file: ../data/box_nan.vtk"))
case("mesh_unknown_velocity_field", "A velocity field the mesh does not have.", ["flowfield", "no field \"Velocity\"", "mesh_unknown_velocity_field.yaml"],
     MESHCASE.replace("velocity: U\n", "velocity: Velocity\n"))
case("mesh_unknown_wall", "A wall name the mesh does not have.", ["flowfield", "walls", "no boundary named \"fuselage\"", "mesh_unknown_wall.yaml"],
     MESHCASE.replace("  outside: stop\n", "  outside: stop\n  walls: [fuselage]\n"))
case("mesh_missing_file", "A mesh file that does not exist.", ["no_such_mesh.vtu", "mesh_missing_file.yaml:"],
     MESHCASE.replace("file: ../data/box.vtk", "file: ../data/no_such_mesh.vtu"))
case("mesh_length_unit_is_time", "flowfield.length_unit in seconds.", ["flowfield.length_unit", "mesh_length_unit_is_time.yaml:"],
     MESHCASE.replace("  velocity: U\n", "  velocity: U\n  length_unit: s\n"))
case("mesh_negative_scale", "A negative transform scale.", ["flowfield.transform", "mesh_negative_scale.yaml:"],
     MESHCASE.replace("  velocity: U\n", "  velocity: U\n  transform: {scale: -1}\n"))


EXPECT = {'vtk_nan_coordinate.vtk': ['vtk_nan_coordinate.vtk:14', 'POINTS value 26 of 27', 'finite'], 'vtk_inf_velocity.vtk': ['vtk_inf_velocity.vtk:37', "VECTORS 'U'", 'finite', "'inf'"], 'vtk_unknown_cell_type.vtk': ['vtk_unknown_cell_type.vtk:20', 'type 42'], 'vtk_negative_point_count.vtk': ['vtk_negative_point_count.vtk:5', 'number of points', '-9'], 'vtk_huge_point_count.vtk': ['vtk_huge_point_count.vtk:5', 'too large for this machine', '90000000000 nodes'], 'vtk_node_index_out_of_range.vtk': ['vtk_node_index_out_of_range.vtk:16', 'cell 0', 'node index 17 out of range'], 'vtk_cells_count_too_large.vtk': ['vtk_cells_count_too_large.vtk:18', 'cell 3 of 4'], 'vtk_truncated.vtk': ['vtk_truncated.vtk:11', 'POINTS value 16 of 27', 'end of file'], 'vtk_binary_truncated.vtk': ['vtk_binary_truncated.vtk: byte 299', 'truncated', 'CELL_TYPES'], 'vtk_empty.vtk': ['vtk_empty.vtk:1', '# vtk DataFile Version'], 'vtk_inverted_cell.vtk': ['vtk_inverted_cell.vtk', 'cell 1 (hexahedron) is inverted'], 'vtk_zero_volume_cell.vtk': ['vtk_zero_volume_cell.vtk', 'cell 1 (hexahedron) has zero volume', 'node id 8'], 'vtk_velocity_wrong_count.vtk': ['vtk_velocity_wrong_count.vtk:37', "VECTORS 'U' value 25 of 27", 'end of file'], 'vtu_truncated_xml.vtu': ['vtu_truncated_xml.vtu:6', 'XML attribute'], 'vtu_offsets_decreasing.vtu': ['vtu_offsets_decreasing.vtu:7', 'offsets', 'cell 1 ends at 5'], 'vtu_nan_point.vtu': ['vtu_nan_point.vtu:5', 'Points', 'not finite'], 'vtu_appended_truncated.vtu': ['vtu_appended_truncated.vtu: byte', 'past the end of the file'], 'vtu_wrong_number_of_points.vtu': ['vtu_wrong_number_of_points.vtu:5', 'expected 36 values, got 27'], 'vtu_not_unstructured.vtu': ['vtu_not_unstructured.vtu:2', 'UnstructuredGrid', 'PolyData'], 'msh_missing_endnodes.msh': ['msh_missing_endnodes.msh:20', '$EndNodes', 'end of file'], 'msh_unknown_node_tag.msh': ['msh_unknown_node_tag.msh:24', 'node tag 42 is not in $Nodes'], 'msh_bad_version.msh': ['msh_bad_version.msh:2', '5.0'], 'msh_nodedata_short.msh': ['msh_nodedata_short.msh:36', 'too short for 9 data entries'], 'msh41_element_count_wrong.msh': ['msh41_element_count_wrong.msh:43', 'expected 4 elements'], 'su2_nelem_too_large.su2': ['su2_nelem_too_large.su2:5', 'NPOIN='], 'su2_node_out_of_range.su2': ['su2_node_out_of_range.su2:4', 'node index 9 out of range'], 'su2_unknown_element_type.su2': ['su2_unknown_element_type.su2:4', 'element type 99'], 'su2_ndime_4.su2': ['su2_ndime_4.su2:1', 'NDIME= 2 or 3'], 'su2_marker_elems_missing.su2': ['su2_marker_elems_missing.su2:18', "marker 'inlet'", 'end of file'], 'tec_too_few_nodes.dat': ['tec_too_few_nodes.dat:15', "zone 'fluid'", "got 'ZONE'"], 'tec_connectivity_out_of_range.dat': ['tec_connectivity_out_of_range.dat:13', 'in 1..9, got 10'], 'tec_binary.plt': ['tec_binary.plt: byte 0', 'binary Tecplot'], 'tec_ordered_zone.dat': ['tec_ordered_zone.dat:2', 'ordered (I, J, K) zones'], 'tec_nan_value.dat': ['tec_nan_value.dat:12', "node 9 variable 'U' is not finite"], 'cgns_not_hdf5.cgns': ['cgns_not_hdf5.cgns', 'cannot open as a CGNS file'], 'cgns_truncated.cgns': ['cgns_truncated.cgns', 'cannot open as a CGNS file'], 'mesh_unknown_extension.xyz': ['mesh_unknown_extension.xyz', "unknown mesh file extension '.xyz'"]}
for _n, _e in EXPECT.items():
    MESHES[_n] = (MESHES[_n][0], _e)


def write(path, data):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "wb" if isinstance(data, bytes) else "w") as f:
        f.write(data)


def main():
    for name, (content, _) in MESHES.items():
        write(os.path.join(HERE, "meshes", name), content)
    with open(os.path.join(HERE, "meshes", "expect.txt"), "w") as f:
        f.write("# Broken mesh files: icetraj-probe FILE --points ../points.csv must refuse each (exit 1..127,\n"
                "# no signal) with a message containing every fragment. <file>: <fragment> | <fragment> ...\n")
        for name, (_, expect) in MESHES.items():
            f.write("%s: %s\n" % (name, " | ".join(expect)))
    for name, content in DATA.items():
        write(os.path.join(HERE, "data", name), content)
    for name, (comment, expect, body, extra) in CASES.items():
        head = "# %s\n" % comment + "".join("# expect: %s\n" % e for e in expect) + "".join(x + "\n" for x in extra)
        write(os.path.join(HERE, "cases", name + ".yaml"), head + body)
    write(os.path.join(HERE, "points.csv"), "x,y,z\n0.5,0.5,0.5\n0.5,0.5,1.2\n")
    # Its fuzz seed: 4 KB, as the fuzzers read at most 64 KB of an input (-max_len=65536).
    write(os.path.join(HERE, "..", "fuzz", "corpus", "vtu", "regress-lzma-header-claims-huge-size.vtu"), lzma_claims_huge(4000))
    # Not refused, warned about: one node 400 times faster than the others (warnings/).
    write(os.path.join(HERE, "warnings", "fast_node.vtk"), replace_once(vtk, "\n2 1 0.5\n", "\n600 1 0.5\n"))
    write(os.path.join(HERE, "warnings", "fast_node_freestream.yaml"),
          "# Runs, with warnings: a mesh node 600 m/s fast in a 1.5 m/s freestream (icetraj-batch).\n" +
          MESHCASE.replace("file: ../data/box.vtk", "file: fast_node.vtk")
          .replace("  outside: stop\n", "  outside: freestream\n  freestream: [1.5 m/s, 0, 0]\n"))


if __name__ == "__main__":
    main()
