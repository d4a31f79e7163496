# A mesh whose velocity field has a NaN.
# expect: flowfield
# expect: box_nan.vtk:37
# expect: finite
# expect: 'nan'
# expect: mesh_file_nan_velocity.yaml
schema: 1
name: bad input corpus, mesh flowfield (tests/bad_inputs)
units: si
model: 4dof
atmosphere:
  pressure_altitude: 0 m
flowfield:
  type: mesh
  file: ../data/box_nan.vtk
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
