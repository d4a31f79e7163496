# Smoke test (ctest: smoke_region_mesh_wall; the C API's capi_tests compare its columns too).
# release.region on a mesh boundary: 6-DOF plates shed from the faces of the "wall" boundary of
# the small mixed-element mesh (tests/data/meshes/mixed.msh) whose centroid lies on z = 0, 0.05 m
# off it along the air-side normal (+z), lying flat on it (orientation: surface) and turned about
# the normal by a uniform yaw; the mesh's linear field then carries them downstream and up.
schema: 1
name: "Smoke: 6-DOF plates shed from a mesh wall (release.region boundary), 200 samples"
units: si
model: 6dof
atmosphere:
  pressure_altitude: 0 m
flowfield:
  type: mesh
  file: ../../tests/data/meshes/mixed.msh
  velocity: U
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
  region:
    boundary: wall
    box: {min: [-1 m, -1 m, -0.001 m], max: [4 m, 2 m, 0.001 m]}
    standoff: 0.05 m
    orientation: surface
  orientation: {euler: [0 deg, 0 deg, 0 deg]}
integration:
  dt: 1e-3 s
  t_max: 5 s
stop:
  plane: {axis: x, at: 2.8 m}
monte_carlo:
  samples: 200
  seed: 5
  sampling: sobol
  vary:
    release.orientation.euler[0]: {uniform: [-180 deg, 180 deg]}
output:
  dir: out/smoke/region_mesh_wall
  trajectories: 0
  plots: false
