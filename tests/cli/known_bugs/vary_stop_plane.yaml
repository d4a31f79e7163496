# Known bug (ctest: smoke_known_bug_vary_stop_plane, disabled until fixed): monte_carlo.vary
# accepts stop.plane.at, and samples.csv records the drawn values, but every sample still stops
# at the nominal plane (the integrator is built once from the nominal case). The same holds for
# gravity[i], flowfield.*, aero.side_force_coefficient, aero.drag_coefficient, integration.dt and
# integration.t_max. When fixed, each crossing x equals the sample's stop.plane.at, within
# [1 ft, 2 ft] (vary_stop_plane.expect).
schema: 1
name: "Known bug: varying stop.plane.at has no effect"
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
integration:
  dt: 1e-4 s
  t_max: 5 s
stop:
  plane: {axis: x, at: 15 ft}
monte_carlo:
  samples: 20
  seed: 1
  vary:
    stop.plane.at: {uniform: [1 ft, 2 ft]}
output:
  dir: out/known_bugs/vary_stop_plane
  trajectories: 0
  plots: false
