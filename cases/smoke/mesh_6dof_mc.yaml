# Smoke test (ctest: smoke_mesh_6dof_mc, and the thread/batch-size determinism tests on a mesh).
# 6-DOF plates carried through the CFD solution on the small mixed-element mesh of
# mesh_box_sphere.yaml (hexes, tets, pyramids, wedges; gmsh .msh 4.1 from tests/data/meshes):
# a Monte Carlo of 300 samples whose lanes share vectors in the mesh flowfield's lane cache, so
# that samples.csv byte-identical across --threads and --batch-size checks that a lane's answers
# never depend on the lanes beside it.
schema: 1
name: "Smoke: 6-DOF plate Monte Carlo through a mixed-element mesh flowfield, 300 samples"
units: si
model: 6dof
atmosphere:
  pressure_altitude: 0 m
flowfield:
  type: mesh
  file: ../../tests/data/meshes/mixed.msh
  velocity: U
  length_unit: m
  velocity_unit: m/s
  outside: stop
gravity: [0, 0, -9.80665]
fragment:
  shape: rectangular_plate
  length: 0.05 m
  breadth: 0.03 m
  thickness: 0.003 m
aero:
  model: flat_plate_6dof
  damping: 0
release:
  position: [0.2 m, 0.5 m, 0.5 m]
  orientation: {euler: [0 deg, 0 deg, 0 deg]}
integration:
  dt: 1e-3 s
  t_max: 5 s
stop:
  plane: {axis: x, at: 2.8 m}
monte_carlo:
  samples: 300
  seed: 7
  sampling: random
  vary:
    fragment.length:              {uniform: [0.03 m, 0.08 m]}
    release.orientation.euler[0]: {uniform: [-30 deg, 30 deg]}
    release.orientation.euler[1]: {uniform: [-60 deg, 60 deg]}
    release.orientation.euler[2]: {uniform: [-90 deg, 90 deg]}
output:
  dir: out/smoke/mesh_6dof_mc
  trajectories: 0
  plots: false
