# Global sensitivity of the Table 3 Monte Carlo (thesis 6.1.3.1, cases/uniform_2d_square_mc.yaml):
# which of its five uncertain inputs (plate size, thickness, initial orientation, CL and CD
# factors) drive the engine-inlet hits, the crossing height and the kinetic energy at the inlet
# plane. The thesis (6.1.3.2.2) could only discuss this qualitatively; here Sobol indices answer it.
# monte_carlo.sensitivity: sobol runs a Saltelli design of N = monte_carlo.samples base rows,
# N (d + 2) = 8192 x 7 = 57,344 trajectories for d = 5 inputs, and writes the first-order (S,
# Saltelli et al. 2010) and total (ST, Jansen 1999) indices with bootstrap 95% intervals to
# summary.json's "sensitivity" and plots/sobol_indices.png. The base design is scrambled Sobol
# (sampling: sobol, 2d = 10 dimensions). Everything else is uniform_2d_square_mc's.
schema: 1
name: Sobol indices of the square plate Monte Carlo, 2D uniform flow (thesis 6.1.3.1, Table 3)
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
  samples: 8192          # N base rows: 8192 x (5 + 2) trajectories
  seed: 1
  sampling: sobol
  sensitivity: sobol
  vary:
    fragment.length:     {uniform: [0.2 ft, 0.5 ft]}
    fragment.thickness:  {uniform: [0.08 ft, 0.16 ft]}
    release.orientation: {uniform: [90 deg, 180 deg]}   # Table 3: initial AOA 0-90 deg
    aero.lift_factor:    {uniform: [0.9, 1.1]}
    aero.drag_factor:    {uniform: [0.9, 1.1]}
  damping_scaling: {reference_length: 0.428 ft, exponent: 2}
output:
  dir: out/uniform_2d_square_sobol
  trajectories: 20
  footprint_bins: 0.25 ft
  plots: true
