# t_max 1e300 s: a trajectory that never ends (and no bound on its steps).
# expect: 1e+306 steps per trajectory
# expect: check the units of dt and t_max
# expect: t_max_steps_beyond_1e9.yaml:28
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
  orientation: 145.63 deg
integration:
  dt: 1e-6 s
  t_max: 1e300 s
stop:
  plane: {axis: x, at: 15 ft}
output:
  dir: out/cli_bad
  trajectories: 1
  plots: false
