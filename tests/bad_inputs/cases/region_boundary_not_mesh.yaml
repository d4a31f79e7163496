# A boundary region in a uniform flowfield, which has no boundaries.
# expect: release.region.boundary: a boundary region needs flowfield.type: mesh
# expect: region_boundary_not_mesh.yaml:23
schema: 1
name: bad input corpus, mesh flowfield (tests/bad_inputs)
units: si
model: 4dof
atmosphere:
  pressure_altitude: 0 m
flowfield:
  type: uniform
  velocity: [1 m/s, 0, 0]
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
  region: {boundary: wall}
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
