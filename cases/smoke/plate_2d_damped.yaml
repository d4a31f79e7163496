# Smoke test (ctest: smoke_plate_2d_damped). Thesis section 6.1.1 (Figs 6.3b, 6.4, 6.5), as
# cases/uniform_2d_square.yaml: a 5.13 x 5.13 x 1.44 in square ice plate shed 0.3 ft ahead of and
# 0.4 ft above a wing leading edge into a uniform 220 kt stream, damping 0.0166 lbf ft s,
# 3-DOF, empirical square-plate curves (eqs 3.58-3.63). The thesis reports y ~ +2.0 ft at the
# inlet plane 15 ft downstream; expected values are in plate_2d_damped.expect.
schema: 1
name: "Smoke: square plate, 2D uniform flow, damped (thesis 6.1.1)"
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
  density: 1.7793 slug/ft^3
aero:
  model: flat_plate_empirical
  damping: 0.0166 lbf*ft*s
release:
  position: [-0.3 ft, 0.4 ft, 0]
  orientation: 145.63 deg
  velocity: [0, 0, 0]
  angular_velocity: 0
integration:
  method: rk4
  dt: 1e-4 s
  t_max: 5 s
stop:
  plane: {axis: x, at: 15 ft}
targets:
  - name: engine_inlet
    circle: {center: [15 ft, 3.5 ft, 0], diameter: 2.5 ft}
  - name: below_inlet
    circle: {center: [15 ft, 1.5 ft, 0], diameter: 1.5 ft}
output:
  dir: out/smoke/plate_2d_damped
  trajectories: 1
  footprint_bins: 0.25 ft
  plots: false
