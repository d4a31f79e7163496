# A release segment whose two points coincide: a region of zero length.
# expect: release.region.segment: the region has zero length
# expect: region_zero_length.yaml:25
schema: 1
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
  region: {segment: [[0.5 m, 0.5 m, 0.5 m], [0.5 m, 0.5 m, 0.5 m]]}
  orientation: 0 deg
integration:
  dt: 1e-3 s
  t_max: 1 s
stop:
  plane: {axis: x, at: 0.9 m}
output:
  dir: out/bad_inputs_region
  trajectories: 1
  plots: false
