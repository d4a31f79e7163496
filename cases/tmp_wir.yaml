# Ice shed from the whole iced leading edge between two span stations, not from one point: the
# headline campaign (cases/wing_iced.yaml: a 6-DOF Monte Carlo of rectangular plates on the iced
# GLC-305 wing, thesis section 6.3.2 extended to Monte Carlo) with release.region instead of
# release.position (docs/case_files.md "release.region").
# Region: the faces of the mesh boundary `wing` whose centroid lies in a box around the leading
# edge from 45% to 55% semispan (z = 2.25 to 2.75 ft; the leading edge runs at x = z tan 28 deg,
# from 1.196 to 1.462 ft there), within 0.06 ft of the chord plane (y): the nose and the glaze
# horns (docs/geometry.md). Points are uniform by area over those faces. Each fragment starts 0.2
# ft off the surface along its outward normal (thesis Fig 6.18 releases 0.2 ft off the leading
# edge), at rest, lying flat on the surface (orientation: surface: body z along the normal), turned
# about the normal by a uniform +-180 deg and tilted off it by +-10 deg in pitch and roll.
# Axes, flowfield, fragment sizes, aero ranges, stop plane and target: as cases/wing_iced.yaml
# (whose header says what each assumes); the target is the same illustrative 1 ft inlet.
# Outcome (20,000 samples, seed 1): 8383 crossed, 11616 struck the wing (most of those shed ahead
# of the nose, which the air drives back into it), P(engine_inlet) = 0.0107 [0.0094, 0.0123]
# (the point release of wing_iced.yaml, whose footprint the inlet was placed in: 0.380). About 3
# plates in 20,000, shed ahead of the nose, reach the wall at the nose and their state blows up
# within one step instead of ending as an impact (with dt 5e-4, 2e-4 and 1e-4 s alike; the flow
# sampled along the path before it is 40-60 m/s): one is counted failed, the others crossed far
# off the plane (no target hit). The cause is not known yet (an RK4 stage in a wall cell?).
schema: 1
name: 6-DOF Monte Carlo, rectangular plates shed from the iced GLC-305 leading edge between 45% and 55% semispan
units: us
model: 6dof
atmosphere:
  pressure_altitude: 0 ft
  temperature: 15 degC
flowfield:
  type: mesh
  file: data/wing_iced.vtu
  generate: {geometry: wing, section: glc305, ice: glaze, speed: 65.2 m/s, mesh: production}
  velocity: U
  outside: freestream
  freestream: [65.2 m/s, 0, 0]
gravity: [0, 0, -32.174]
fragment:
  shape: rectangular_plate
  length: 12 in
  breadth: 6 in
  thickness: 0.314 in
  density: 1.7793 slug/ft^3
aero:
  model: flat_plate_6dof
  damping: 0.0166 lbf*ft*s
release:
  region:
    boundary: wing
    box: {min: [1.0 ft, -0.04 ft, 2.25 ft], max: [1.55 ft, 0.04 ft, 2.75 ft]}
    standoff: 0.2 ft
    orientation: surface
  orientation: {euler: [0 deg, 0 deg, 0 deg]}
integration:
  # 5e-4 s, not the thesis' TINC = 1e-4 s: a convergence study on the first 2000 samples of this
  # campaign (dt 1e-4 / 2e-4 / 5e-4 s) moved the median crossing point by 1e-6 m and the 90th
  # percentile by 1.3e-4 m, and changed 1 of 2000 target hits (P = 0.3650 / 0.3650 / 0.3645, against
  # a 95% interval of +-0.021): the answer is converged and the campaign runs 4.3x faster.
  dt: 5e-4 s
  t_max: 2 s
stop:
  plane: {axis: x, at: 10.1093 ft}
  on_impact: true
targets:
  - name: engine_inlet
    circle: {center: [10.1093 ft, 1.5 ft, 2.0 ft], diameter: 1 ft}
monte_carlo:
  samples: 20000
  seed: 1
  sampling: random
  vary:
    fragment.length:              {uniform: [0.7 ft, 1.3 ft]}
    fragment.breadth:             {uniform: [0.4 ft, 0.6 ft]}
    fragment.thickness:           {uniform: [0.02 ft, 0.03 ft]}
    release.orientation.euler[0]: {uniform: [-180 deg, 180 deg]}
    release.orientation.euler[1]: {uniform: [-10 deg, 10 deg]}
    release.orientation.euler[2]: {uniform: [-10 deg, 10 deg]}
    aero.lift_factor:             {uniform: [0.9, 1.1]}
    aero.drag_factor:             {uniform: [0.9, 1.1]}
  damping_scaling: {reference_length: 1 ft, exponent: 2}
output:
  dir: /tmp/wir1
  trajectories: 1115
  footprint_bins: [0.1 ft, 0.1 ft]
  plots: true
