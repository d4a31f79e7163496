# A release rectangle whose edge vectors are parallel: a region of zero area.
# expect: release.region.rectangle: the region has zero area
# expect: region_zero_area.yaml:26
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
  region:
    rectangle: {center: [0.5 m, 0.5 m, 0.5 m], u: [0.1 m, 0, 0], v: [0.3 m, 0, 0]}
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
