# A criterion whose kinetic energy is given in grams.
# expect: targets[0].criteria[0].kinetic_energy
# expect: expected an energy
# expect: "100 g" (a mass)
# expect: criterion_wrong_dimension.yaml:36
schema: 1
name: bad input corpus (tests/bad_inputs)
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
targets:
  - name: engine_inlet
    circle: {center: [15 ft, 3.5 ft, 0], diameter: 2.5 ft}
    criteria:
      - {name: damaging, kinetic_energy: ">= 100 g"}
output:
  dir: out/bad_inputs
  trajectories: 1
  plots: false
