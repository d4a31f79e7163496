# Smoke test (ctest: smoke_vacuum_3dof): a ballistic throw in vacuum (aero.model: none), 3-DOF,
# SI units. Closed form: x = u0 t, y = v0 t - g t^2 / 2. With u0 = 12 m/s, v0 = 3 m/s,
# g = 9.80665 m/s^2 and the stop plane x = 5 m: t = 5/12 s, y = 3 t - 4.903325 t^2
# = 0.398727... m, v = 3 - g t = -1.086104... m/s. RK4 is exact for this quadratic motion and the
# crossing is located on a cubic Hermite interpolant, so the checks are tight (1e-9).
schema: 1
name: "Smoke: ballistic throw in vacuum, 3-DOF (closed form)"
units: si
model: 3dof
flowfield:
  type: uniform
  velocity: [0, 0, 0]
gravity: [0, -9.80665, 0]
fragment:
  shape: square_plate
  length: 0.1 m
  thickness: 0.01 m
aero:
  model: none
release:
  position: [0, 0, 0]
  orientation: 30 deg
  velocity: [12 m/s, 3 m/s, 0]
integration:
  dt: 1e-3 s
  t_max: 2 s
stop:
  plane: {axis: x, at: 5 m}
output:
  dir: out/smoke/vacuum_3dof
  trajectories: 1
  plots: false
