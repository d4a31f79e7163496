# Varying a key that is set once per campaign (the stop plane) is refused, naming key and line.
# expect: monte_carlo.vary.stop.plane.at
# expect: set once per campaign
# expect: vary_campaign_wide_key.yaml:36
schema: 1
name: "Refused: varying stop.plane.at"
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
