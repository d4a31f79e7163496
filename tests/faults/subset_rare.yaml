# Subset simulation killed and resumed (tests/faults/CMakeLists.txt faults_kill_resume_subset): the
# Table 3 plate of cases/uniform_2d_square_mc.yaml with the inlet moved up into the footprint's tail.
schema: 1
name: subset simulation kill and resume (faults), the Table 3 plate in uniform air, inlet in the tail (P about 5e-3)
units: us
model: 3dof
atmosphere: {pressure_altitude: 15000 ft, temperature: -9 degC}
flowfield: {type: uniform, velocity: [220 kt, 0, 0]}
gravity: [0, -32.174, 0]
fragment: {shape: square_plate, length: 5.13 in, thickness: 1.44 in, density: 1.7793 slug/ft^3}
aero: {model: flat_plate_empirical, damping: 0.0166 lbf*ft*s}
release: {position: [-0.3 ft, 0.4 ft, 0], orientation: 145.63 deg}
integration: {dt: 1e-3 s, t_max: 5 s}
stop: {plane: {axis: x, at: 15 ft}}
targets:
  - name: inlet
    circle: {center: [15 ft, 1.28 m, 0], diameter: 0.44 m}
monte_carlo:
  samples: 40000
  method: subset_simulation
  subset: {target: inlet, samples_per_level: 2000}
  vary:
    fragment.length:     {uniform: [0.2 ft, 0.5 ft]}
    fragment.thickness:  {uniform: [0.08 ft, 0.16 ft]}
    release.orientation: {uniform: [90 deg, 180 deg]}
    aero.lift_factor:    {uniform: [0.9, 1.1]}
    aero.drag_factor:    {uniform: [0.9, 1.1]}
  damping_scaling: {reference_length: 0.428 ft, exponent: 2}
output: {trajectories: 0, plots: false}
