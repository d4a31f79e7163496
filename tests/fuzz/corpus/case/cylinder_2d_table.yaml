# Smoke test (ctest: smoke_cylinder_2d_table): 3-DOF square plate in the analytic potential flow
# past a circular cylinder (radius 1 ft, axis along z through the origin; 220 kt freestream along
# +x), aerodynamics from the tabulated empirical curves (aero.model: table,
# cases/aero/square_plate_empirical.csv, resolved relative to this file). Released 3 ft ahead of
# and 0.3 ft above the cylinder's stagnation line, the plate is carried over the cylinder
# and crosses the plane 10 ft behind its axis (regression values in cylinder_2d_table.expect).
schema: 1
name: "Smoke: square plate past an analytic cylinder, 3-DOF, tabulated aerodynamics"
units: us
model: 3dof
atmosphere:
  pressure_altitude: 15000 ft
  temperature: -9 degC
flowfield:
  type: analytic
  kind: cylinder
  radius: 1 ft
  center: [0, 0, 0]
  velocity: [220 kt, 0, 0]
gravity: [0, -32.174, 0]
fragment:
  shape: square_plate
  length: 5.13 in
  thickness: 1.44 in
  density: 1.7793 slug/ft^3
aero:
  model: table
  table: ../aero/square_plate_empirical.csv
  damping: 0.0166 lbf*ft*s
release:
  position: [-3 ft, 0.3 ft, 0]
  orientation: 145.63 deg
integration:
  dt: 1e-4 s
  t_max: 5 s
stop:
  plane: {axis: x, at: 10 ft}
  on_impact: true
output:
  dir: out/smoke/cylinder_2d_table
  trajectories: 1
  footprint_bins: 0.25 ft
  plots: false
