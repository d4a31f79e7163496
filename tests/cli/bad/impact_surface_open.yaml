# stop.impact_surfaces: a surface that is not closed (one triangle).
# expect: closed surface
# expect: stop.impact_surfaces
# expect: open_surface.stl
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
  dt: 1e-4 s
  t_max: 1 s
stop:
  plane: {axis: x, at: 15 ft}
  impact_surfaces: data/open_surface.stl
output:
  dir: out/cli_bad
  trajectories: 1
  plots: false
