// icetraj 2D test mesh: the rectangle [0,2] x [0,1], quads for x < 1 and triangles for x > 1.
SetFactory("OpenCASCADE");
Rectangle(1) = {0, 0, 0, 1, 1};
Rectangle(2) = {1, 0, 0, 1, 1};
BooleanFragments{ Surface{1, 2}; Delete; }{}
e = 1e-6;
Transfinite Curve{ Curve In BoundingBox{-e, -e, -e, 1 + e, 1 + e, e} } = 4;
Transfinite Surface{1};
Recombine Surface{1};
Mesh.MeshSizeMax = 0.3;
Physical Surface("fluid") = {1, 2};
Physical Curve("inlet") = Curve In BoundingBox{-e, -e, -e, e, 1 + e, e};
Physical Curve("outlet") = Curve In BoundingBox{2 - e, -e, -e, 2 + e, 1 + e, e};
Physical Curve("wall") = {Curve In BoundingBox{-e, -e, -e, 2 + e, e, e}, Curve In BoundingBox{-e, 1 - e, -e, 2 + e, 1 + e, e}};
