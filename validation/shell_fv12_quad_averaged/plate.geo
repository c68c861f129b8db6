// NAFEMS FV12 free thin square plate, 10 × 10 m (thickness in model.yaml), n × n bilinear
// quadrilaterals (gmsh -2 -setnumber n 16 plate.geo). Units: m.
If (!Exists(n))
  n = 16;
EndIf
Point(1) = {0, 0, 0};
Point(2) = {10, 0, 0};
Point(3) = {10, 10, 0};
Point(4) = {0, 10, 0};
Line(1) = {1, 2};
Line(2) = {2, 3};
Line(3) = {3, 4};
Line(4) = {4, 1};
Curve Loop(1) = {1, 2, 3, 4};
Plane Surface(1) = {1};
Transfinite Curve{1, 2, 3, 4} = n + 1;
Transfinite Surface{1};
Recombine Surface{1};
Physical Surface("plate") = {1};
