# Smoke: a compact ice chunk (sphere_drag) carried through a CFD solution on a small mixed-element
# mesh (hexes, tets, pyramids, wedges; gmsh .msh 4.1 from tests/data/meshes) to a stop plane.
schema: 1
name: Sphere-drag chunk through a mixed-element mesh flowfield
units: si
model: 4dof
atmosphere:
  pressure_altitude: 0 m
flowfield:
  type: mesh
  file: ../../tests/data/meshes/mixed.msh
  velocity: U
  length_unit: m
  velocity_unit: m/s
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
  t_max: 5 s
stop:
  plane: {axis: x, at: 2.8 m}
output:
  dir: out/smoke_mesh
  trajectories: 1
  plots: false
