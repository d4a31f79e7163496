# A boundary region whose box holds no face centroid of the boundary.
# expect: release.region.box: no face of boundary
# expect: region_box_clips_nothing.yaml:27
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
    boundary: boundary
    box: {min: [5 m, 5 m, 5 m], max: [6 m, 6 m, 6 m]}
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
