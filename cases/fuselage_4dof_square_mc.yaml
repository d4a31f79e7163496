# Thesis section 6.2.3.1 (Table 3, Figs 6.23b, 6.24b): 4-DOF Monte Carlo of square plates shed
# from a fuselage side in uniform flow, footprint at the engine inlet plane 45 ft downstream,
# damping 0.0166 lbf ft s scaled by eq 6.1. Axes as in fuselage_4dof_square.yaml. The thesis
# gives no inlet position for these cases; the target below (2.5 ft diameter centred 3 ft below
# the release line, where the thesis finds the footprint concentrated) is an assumption.
schema: 1
name: Square plate Monte Carlo shed from a fuselage, 4-DOF, uniform flow (thesis 6.2.3.1)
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
targets:
  - name: engine_inlet
    circle: {center: [-45 ft, 0, 3 ft], diameter: 2.5 ft}
monte_carlo:
  samples: 60000
  seed: 1
  vary:
    fragment.length:     {uniform: [0.2 ft, 0.5 ft]}
    fragment.thickness:  {uniform: [0.08 ft, 0.16 ft]}
    release.orientation: {uniform: [0 deg, 90 deg]}   # air along -x: delta is the initial AOA
    aero.lift_factor:    {uniform: [0.9, 1.1]}
    aero.drag_factor:    {uniform: [0.9, 1.1]}
  damping_scaling: {reference_length: 0.428 ft, exponent: 2}
output:
  dir: out/fuselage_4dof_square_mc
  trajectories: 20
  footprint_bins: [0.5 ft, 0.5 ft]
