# Smoke test (ctest: smoke_square_6dof_table6): 6-DOF trajectory of the thesis' 5.13 x 5.13 x
# 1.44 in square plate shed from a fuselage side into a uniform 220 kt stream (the setup of thesis
# section 6.2.1, flown with the 6-DOF model as in 6.3.1), damped, with the six-component table
# aero.model: table6 (cases/aero/square_plate_empirical_6.csv, CN CA CY Cl Cm Cn versus alpha and
# beta, tabulated from flat_plate_6dof; resolved relative to this file). Airplane axes: x forward
# (air along -x), y outboard, z down, gravity +z. Regression values in square_6dof_table6.expect.
schema: 1
name: "Smoke: square plate shed from a fuselage, 6-DOF, table6 aerodynamics"
units: us
model: 6dof
atmosphere:
  pressure_altitude: 15000 ft
  temperature: -9 degC
flowfield:
  type: uniform
  velocity: [-220 kt, 0, 0]
gravity: [0, 0, 32.174]
fragment:
  shape: square_plate
  length: 5.13 in
  thickness: 1.44 in
  density: 1.7793 slug/ft^3
aero:
  model: table6
  table: ../aero/square_plate_empirical_6.csv
  damping: 0.0166 lbf*ft*s
release:
  position: [0, 0, 0]
  orientation: {euler: [0.6 rad, 0 deg, -90 deg]}
  angular_velocity: [0, 0, 0]
integration:
  dt: 1e-4 s
  t_max: 5 s
stop:
  plane: {axis: x, at: -45 ft}
output:
  dir: out/smoke/square_6dof_table6
  trajectories: 1
  footprint_bins: [0.5 ft, 0.5 ft]
  plots: false
