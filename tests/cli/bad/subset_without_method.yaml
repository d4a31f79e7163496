# monte_carlo.subset without the method that reads it.
# expect: monte_carlo.subset
# expect: needs monte_carlo.method: subset_simulation
# expect: subset_without_method.yaml:40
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
  dt: 5e-4 s
  t_max: 1 s
stop:
  plane: {axis: x, at: 15 ft}
targets:
  - name: engine_inlet
    circle: {center: [15 ft, 3.5 ft, 0], diameter: 2.5 ft}
output:
  dir: out/cli_bad
  trajectories: 1
  plots: false
monte_carlo:
  samples: 100
  subset: {target: engine_inlet}
  vary:
    fragment.length: {uniform: [0.2 ft, 0.5 ft]}
    release.orientation: {uniform: [90 deg, 180 deg]}
