# Smoke test (ctest: smoke_fuselage_4dof). Thesis section 6.2.1.1 (Fig 6.14, damped), as
# cases/fuselage_4dof_square.yaml: 4-DOF trajectory of the 5.13 x 5.13 x 1.44 in square plate shed
# from the side of a fuselage into a uniform 220 kt stream, to the engine inlet plane 45 ft
# downstream. Airplane axes: x forward (air moves along -x), y outboard, z down, gravity +z.
# Empirical square-plate curves with the side force of eqs 3.62-3.63. The thesis reports the
# plate settling broadside with a positive y displacement at the inlet plane.
schema: 1
name: "Smoke: square plate shed from a fuselage, 4-DOF, damped (thesis 6.2.1)"
units: us
model: 4dof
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
  model: flat_plate_empirical
  damping: 0.0166 lbf*ft*s
release:
  position: [0, 0, 0]
  orientation: 0.6 rad
integration:
  dt: 1e-4 s
  t_max: 5 s
stop:
  plane: {axis: x, at: -45 ft}
output:
  dir: out/smoke/fuselage_4dof
  trajectories: 1
  footprint_bins: [0.5 ft, 0.5 ft]
  plots: false
