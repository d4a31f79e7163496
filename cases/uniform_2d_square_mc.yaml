# Thesis section 6.1.3.1 (Table 3, Fig 6.8b): Monte Carlo of square ice plates shed in 2D uniform
# 220 kt flow, 60,000 samples, with damping 0.0166 lbf ft s scaled with plate length by eq 6.1
# (L0 = 0.428 ft). The engine inlet (2.5 ft diameter, centre 3.5 ft above the leading edge, 15 ft
# downstream) is the target: in 2D it is the segment y in [2.25, 4.75] ft of the stop plane.
# Aerodynamics: the empirical square-plate curves (eqs 3.58-3.63), CL and CD varied +-10%.
# Initial orientation: Table 3 varies it over 0-90 deg, and the thesis' Monte Carlo script names
# that angle the "Initial AOA" (appendix C); section 6.1.3.2.2 finds small initial angles of
# attack give the largest upward displacements. In our frame (delta from +x toward +y, air along
# +x) a nose-up angle of attack a into the oncoming air is delta = 180 deg - a (the nominal
# 145.63 deg of section 6.1.1 is a = 34.37 deg), so Table 3's range is delta in [90, 180] deg.
schema: 1
name: Square plate Monte Carlo, 2D uniform flow, damped (thesis 6.1.3.1, Table 3)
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
  # 5e-4 s, not the thesis' TINC = 1e-4 s: a convergence study on all 60,000 samples of this
  # campaign (same seed, so sample i has the same inputs at every dt) against dt = 1e-4 s: at
  # 2e-4 / 5e-4 / 1e-3 s no / no / 2 target hits changed (P = 0.1360 at all three, against a 95%
  # interval of +-0.0027), and the 99th percentile of the crossing-height change was 2.5e-6 /
  # 4.4e-5 / 4.4e-4 m (median 1e-10 / 1e-8 / 3e-7 m): converged, and 5x fewer steps.
  dt: 5e-4 s
  t_max: 5 s
stop:
  plane: {axis: x, at: 15 ft}
targets:
  - name: engine_inlet
    circle: {center: [15 ft, 3.5 ft, 0], diameter: 2.5 ft}
monte_carlo:
  samples: 60000
  seed: 1
  sampling: random
  vary:
    fragment.length:     {uniform: [0.2 ft, 0.5 ft]}
    fragment.thickness:  {uniform: [0.08 ft, 0.16 ft]}
    release.orientation: {uniform: [90 deg, 180 deg]}   # Table 3: initial AOA 0-90 deg
    aero.lift_factor:    {uniform: [0.9, 1.1]}
    aero.drag_factor:    {uniform: [0.9, 1.1]}
  damping_scaling: {reference_length: 0.428 ft, exponent: 2}
output:
  dir: out/uniform_2d_square_mc
  trajectories: 20
  footprint_bins: 0.25 ft
  plots: true
