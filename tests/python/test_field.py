"""icetraj.Flowfield: from a CFD file, from arrays; sampling, in-place velocity, refused arrays."""
import csv

import numpy as np
import pytest

import icetraj
from meshes import box, linear_velocity


def test_read_samples_what_icetraj_probe_gives(source_dir):
    meshes = source_dir / "tests/data/meshes"
    field = icetraj.Flowfield.read(meshes / "mixed_appended_zlib.vtu", velocity="U")  # as tools/probe.cmake
    with open(meshes / "probe_expected.csv", newline="") as f:  # "outside": no cell holds the point
        rows = [[float(v) for v in r[:3]] + ([float(v) for v in r[3:]] if r[3] != "outside" else [np.nan] * 3 + [-1])
                for r in list(csv.reader(f))[1:]]
    expected = np.array(rows)
    velocity, cell = field.sample(np.ascontiguousarray(expected[:, :3]))
    inside = expected[:, 6] >= 0
    assert np.allclose(velocity[inside], expected[inside, 3:6], rtol=1e-12, atol=1e-12)
    assert np.isnan(velocity[~inside]).all() and (~inside).sum() == 3
    assert list(cell) == list(expected[:, 6].astype(np.int64))
    assert field.dimension == 3 and field.node_count > 0 and field.cell_count > 0
    with pytest.raises(icetraj.InputError, match="length_unit = \"furlong\""):
        icetraj.Flowfield.read(meshes / "mixed.msh", length_unit="furlong")
    with pytest.raises(icetraj.InputError):
        icetraj.Flowfield.read(meshes / "no_such.vtu")


def box_field(**kw):
    points, types, offsets, conn, floor = box()
    return icetraj.Flowfield.from_arrays(points, types, offsets, conn, linear_velocity(points),
                                         boundaries={"floor": floor}, walls=["floor"], **kw), points


def test_from_arrays_interpolates_and_takes_new_velocities_in_place():
    field, points = box_field()
    assert (field.node_count, field.cell_count, field.dimension) == (64, 27, 3)
    assert "floor" in field.boundary_names
    q = np.array([[0.1, 0.2, 0.3], [0.5, 0.5, 0.5], [0.9, 0.05, 0.7], [2.0, 0.5, 0.5]])
    velocity, cell = field.sample(q)
    assert np.allclose(velocity[:3], linear_velocity(q[:3]), rtol=0, atol=1e-13)
    assert np.isnan(velocity[3]).all() and cell[3] == -1 and (cell[:3] >= 0).all()
    assert cell[0] == 0 and cell[1] == 13  # the host's own cell numbers
    field.set_velocity(2.0 * linear_velocity(points))
    assert np.allclose(field.sample(q[:3])[0], 2.0 * linear_velocity(q[:3]), rtol=0, atol=1e-13)
    free, _ = box_field(outside="freestream", freestream=[3.0, 0.0, 0.0])
    assert list(free.sample(q[3:])[0][0]) == [3.0, 0.0, 0.0]


def test_uniform_field():
    field = icetraj.Flowfield.uniform([10.0, 0.0, 0.0])
    velocity, cell = field.sample([[0.0, 0.0, 0.0], [5.0, 1.0, 2.0]])
    assert velocity.tolist() == [[10.0, 0.0, 0.0]] * 2 and cell.tolist() == [-1, -1]
    field.set_velocity([0.0, 5.0, 0.0])
    assert field.sample([[0.0, 0.0, 0.0]])[0].tolist() == [[0.0, 5.0, 0.0]]


def refused(match, **change):
    points, types, offsets, conn, floor = box()
    args = dict(points=points, cell_types=types, offsets=offsets, connectivity=conn, velocity=linear_velocity(points))
    args.update(change)
    with pytest.raises(icetraj.InputError, match=match) as e:
        icetraj.Flowfield.from_arrays(**args)
    assert isinstance(e.value, ValueError)


def test_wrong_arrays_are_refused_by_name():
    points, types, offsets, conn, _ = box()
    u = linear_velocity(points)
    refused("points: expected a float64 array, got float32", points=points.astype(np.float32))
    refused(r"points: expected shape \(n, 3\), got \(64, 2\)", points=np.ascontiguousarray(points[:, :2]))
    refused(r"points: expected shape \(n, 3\), got \(192,\)", points=points.reshape(-1))
    refused("velocity: the array is not C-contiguous", velocity=np.repeat(u, 2, axis=0)[::2])
    refused("velocity: the array is not C-contiguous", velocity=np.asfortranarray(u))
    refused("types: expected an array of integers, got float64", cell_types=types.astype(np.float64))
    refused("points: expected a float64 array, got >f8", points=points.astype(">f8"))
    unaligned = np.zeros(points.nbytes + 8, dtype=np.uint8)[1:1 + points.nbytes].view(np.float64).reshape(points.shape)
    unaligned[...] = points
    assert not unaligned.flags.aligned
    refused("points: the array's values are not aligned", points=unaligned)
    # other integer dtypes are converted (each value checked), and the mesh is the same
    icetraj.Flowfield.from_arrays(points, types.astype(np.int64), offsets.astype(np.uint32), conn.astype(np.int32), u)
    big = conn.astype(np.uint64)
    big[0] = 2**63 + 5
    refused(r"connectivity\[0\] = 9223372036854775813: out of the range of int64", connectivity=big)
    bad = u.copy()
    bad[17, 1] = np.nan
    refused(r"velocity\[52\] = nan \(node 17\): not finite", velocity=bad)
    bad = conn.copy()
    bad[68] = 900
    refused(r"connectivity\[68\] = 900", connectivity=bad)
    bad = types.copy()
    bad[3] = 7
    refused("7", cell_types=bad)
    inverted = conn.copy().reshape(-1, 8)
    inverted[5] = inverted[5][[4, 5, 6, 7, 0, 1, 2, 3]]
    refused("cell 5", connectivity=inverted.reshape(-1))
    refused("velocity", velocity=u[:10])
    with pytest.raises(icetraj.InputError, match="walls: 'roof' is not one of the boundaries"):
        icetraj.Flowfield.from_arrays(points, types, offsets, conn, u, walls=["roof"])


def test_wrong_arrays_for_sampling_and_new_velocities():
    field, points = box_field()
    with pytest.raises(icetraj.InputError, match="points: expected a float64 array, got int64"):
        field.sample(np.zeros((2, 3), dtype=np.int64))
    with pytest.raises(icetraj.InputError, match=r"points: expected shape \(n, 3\)"):
        field.sample(np.zeros((2, 4)))
    with pytest.raises(icetraj.InputError, match="not C-contiguous"):
        field.sample(np.zeros((4, 3))[::2])
    with pytest.raises(icetraj.InputError, match=r"points\[4\] = nan \(point 1\)"):
        field.sample([[0.5, 0.5, 0.5], [0.5, np.nan, 0.5]])
    with pytest.raises(icetraj.InputError, match="u"):
        field.set_velocity(np.zeros((10, 3)))
    with pytest.raises(icetraj.InputError, match=r"expected shape \(3,\)"):
        icetraj.Flowfield.uniform([1.0, 0.0, 0.0]).set_velocity(np.zeros((2, 3)))
