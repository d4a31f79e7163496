# 25 km: above the ISA model's 20 km (the parser allowed 86 km, then the model failed without a line).
# expect: atmosphere.pressure_altitude
# expect: -610 m to 20 km
# expect: pressure_altitude_above_model.yaml:10
schema: 1
name: broken case for the CLI tests
units: us
model: 3dof
atmosphere:
  pressure_altitude: 25 km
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
  dt: 2 s
  t_max: 1 s
stop:
  plane: {axis: x, at: 15 ft}
output:
  dir: out/cli_bad
  trajectories: 1
  plots: false
