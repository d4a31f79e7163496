// icetraj test mesh: the box [0,3] x [0,1] x [0,1] in three blocks along x:
// hexahedra (x < 1), tetrahedra with pyramids at the quad faces (1 < x < 2), wedges (x > 2).
SetFactory("OpenCASCADE");
Box(1) = {0, 0, 0, 1, 1, 1};
Box(2) = {1, 0, 0, 1, 1, 1};
Box(3) = {2, 0, 0, 1, 1, 1};
BooleanFragments{ Volume{1, 2, 3}; Delete; }{}
e = 1e-6;
n = 3;
// hex block: every curve and surface transfinite, surfaces recombined
Transfinite Curve{ Curve In BoundingBox{-e, -e, -e, 1 + e, 1 + e, 1 + e} } = n;
Transfinite Surface{ Surface In BoundingBox{-e, -e, -e, 1 + e, 1 + e, 1 + e} };
Recombine Surface{ Surface In BoundingBox{-e, -e, -e, 1 + e, 1 + e, 1 + e} };
Transfinite Volume{1};
// wedge block: transfinite, triangles on z = 0 and z = 1, quads on the sides
Transfinite Curve{ Curve In BoundingBox{2 - e, -e, -e, 3 + e, 1 + e, 1 + e} } = n;
Transfinite Surface{ Surface In BoundingBox{2 - e, -e, -e, 3 + e, 1 + e, 1 + e} };
Recombine Surface{ Surface In BoundingBox{2 - e, -e, -e, 2 + e, 1 + e, 1 + e} };
Recombine Surface{ Surface In BoundingBox{3 - e, -e, -e, 3 + e, 1 + e, 1 + e} };
Recombine Surface{ Surface In BoundingBox{2 - e, -e, -e, 3 + e, e, 1 + e} };
Recombine Surface{ Surface In BoundingBox{2 - e, 1 - e, -e, 3 + e, 1 + e, 1 + e} };
Transfinite Volume{3};
Mesh.MeshSizeMax = 0.5;
Physical Volume("fluid") = {1, 2, 3};
Physical Surface("inlet") = Surface In BoundingBox{-e, -e, -e, e, 1 + e, 1 + e};
Physical Surface("outlet") = Surface In BoundingBox{3 - e, -e, -e, 3 + e, 1 + e, 1 + e};
Physical Surface("wall") = {Surface In BoundingBox{-e, -e, -e, 3 + e, e, 1 + e},
                            Surface In BoundingBox{-e, 1 - e, -e, 3 + e, 1 + e, 1 + e},
                            Surface In BoundingBox{-e, -e, -e, 3 + e, 1 + e, e},
                            Surface In BoundingBox{-e, -e, 1 - e, 3 + e, 1 + e, 1 + e}};
