# The headline campaign: a 6-DOF Monte Carlo of rectangular ice plates shed at 50% semispan of
# the iced GLC-305 wing (thesis section 6.3.2, Fig 6.29, extended to Monte Carlo as chapter 4 and
# section 6.1.3 do in 2D; the thesis could not afford this in 3D: 3.5 minutes per trajectory).
# 20,000 samples; the plate sizes vary over Table 4's ranges, the release attitude by +-20 deg in
# yaw and +-10 deg in pitch and roll about the single-trajectory case's, the aero coefficients by
# +-10%, damping scaled by eq 6.1 (L0 = 1 ft). Target: an illustrative aft-mounted engine inlet,
# 1 ft in diameter on the stop plane, centred 1.5 ft off the chord plane and 2 ft up the span (the
# tunnel model has no engine: the target sits in the footprint so that P(inlet) is a number worth
# converging; move it to your airplane's inlet).
# Axes: the half wing stands on the tunnel's reflection plane as in the WSU 7 x 10 ft tunnel
# (thesis 3.1.3): x downstream (air at 146 mph = 65.2 m/s along +x), z up the span from the root
# (z = 0, the symmetry plane), y normal to the chord plane (the thesis' "lateral" direction:
# its y-displacements are away from (+) or toward the wing), so gravity is -z. Root leading edge
# at the origin; the 50% semispan leading edge is at x = 30 in tan 28 deg = 1.3293 ft, z = 2.5 ft.
# Release: 0.22 ft ahead of and 0.2 ft off that leading edge (thesis Fig 6.18); trajectories end
# 9 ft downstream of the release (x = 10.109 ft; the thesis' "x from 1 to 10 ft").
# Flowfield: made on first use by flowfield.generate (icetraj-flowgen): the GLC-305 wing (28 deg
# leading-edge sweep, 60 in semispan, taper 0.4, 4 deg washout), with flowgen's synthetic two-horn
# glaze ice along the leading edge (the LEWICE 3D shape is not public; NOT LEWICE), meshed with gmsh (tetrahedra
# with prism layers at the wing), incompressible potential flow solved on it (docs/geometry.md).
# The thesis used FLUENT solutions of the wing with its streamlined body: we model neither the
# body nor the tunnel walls (a large box far field) nor viscosity. Sea-level standard air.
schema: 1
name: 6-DOF Monte Carlo, rectangular plates shed from the iced GLC-305 wing (thesis 6.3.2)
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
  position: [1.1093 ft, 0.2 ft, 2.5 ft]
  orientation: {euler: [145.62 deg, 0 deg, -90 deg]}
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
    release.orientation.euler[0]: {uniform: [125.62 deg, 165.62 deg]}
    release.orientation.euler[1]: {uniform: [-10 deg, 10 deg]}
    release.orientation.euler[2]: {uniform: [-100 deg, -80 deg]}
    aero.lift_factor:             {uniform: [0.9, 1.1]}
    aero.drag_factor:             {uniform: [0.9, 1.1]}
  damping_scaling: {reference_length: 1 ft, exponent: 2}
output:
  dir: out/wing_iced
  trajectories: 20
  footprint_bins: [0.1 ft, 0.1 ft]
  plots: true
