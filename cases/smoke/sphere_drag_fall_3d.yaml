# Smoke test (ctest: smoke_sphere_drag_fall_3d): a 3-D fall with sphere_drag (constant CD on the
# reference area, no lift, no moment) onto the sphere of an analytic potential-flow field, 6-DOF,
# SI units, in still air (freestream 0: the sphere is only a wall). Closed form of a fall from
# rest under quadratic drag: v_t = sqrt(2 m g / (rho S CD)), z(t) - z0 = (v_t^2/g) ln cosh(g t / v_t).
# Plate 0.1 x 0.1 x 0.005 m of ice (917 kg/m^3): m = 0.04585 kg; S = 0.01 m^2; CD = 1;
# rho = 1.225 kg/m^3; g = 9.80665 m/s^2: v_t = 8.567951 m/s. Released at z = -10 m above a
# sphere of radius 0.5 m at the origin (z down), it strikes the sphere's top (0, 0, -0.5) after a
# fall of h = 9.5 m: t = (v_t/g) acosh(exp(g h / v_t^2)) = 1.696585 s, speed
# v_t tanh(g t / v_t) = 8.222506 m/s.
schema: 1
name: "Smoke: sphere-drag fall onto an analytic sphere, 6-DOF (closed form)"
units: si
model: 6dof
atmosphere:
  density: 1.225 kg/m^3
flowfield:
  type: analytic
  kind: sphere
  radius: 0.5 m
  center: [0, 0, 0]
  velocity: [0, 0, 0]
gravity: [0, 0, 9.80665]
fragment:
  shape: square_plate
  length: 0.1 m
  thickness: 0.005 m
  density: 917 kg/m^3
  reference_area: 0.01 m^2
aero:
  model: sphere_drag
  drag_coefficient: 1.0
release:
  position: [0, 0, -10 m]
  orientation: {euler: [0 deg, 20 deg, 10 deg]}
  velocity: [0, 0, 0]
  angular_velocity: [0, 0, 0]
integration:
  dt: 1e-3 s
  t_max: 5 s
stop:
  on_impact: true
output:
  dir: out/smoke/sphere_drag_fall_3d
  trajectories: 1
  plots: false
