# A table6 without its Cn column.
# expect: aero.table
# expect: aero6_missing_cn.csv:1
# expect: missing column Cn
# expect: aero_table6_missing_column.yaml
schema: 1
name: bad input corpus (tests/bad_inputs)
units: us
model: 6dof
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
  model: table6
  table: ../data/aero6_missing_cn.csv
  damping: 0.0166 lbf*ft*s
release:
  position: [-0.3 ft, 0.4 ft, 0]
integration:
  dt: 1e-4 s
  t_max: 1 s
stop:
  plane: {axis: x, at: 15 ft}
output:
  dir: out/bad_inputs
  trajectories: 1
  plots: false
