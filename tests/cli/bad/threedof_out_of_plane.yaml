# 3dof moves in the x-y plane: a release velocity with a z component.
# expect: 3dof moves in the x-y plane
# expect: threedof_out_of_plane.yaml
# expect: release.velocity[2]
# expect: threedof_out_of_plane.yaml:26
schema: 1
name: broken case for the CLI tests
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
  velocity: [0, 0, 1 ft/s]
  orientation: 145.63 deg
integration:
  dt: 1e-4 s
  t_max: 1 s
stop:
  plane: {axis: x, at: 15 ft}
output:
  dir: out/cli_bad
  trajectories: 1
  plots: false
