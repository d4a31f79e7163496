"""icetraj.Batch: fragments stepped to a host's times, in uniform air and in a mesh with a wall."""
import numpy as np
import pytest

import icetraj
from meshes import box


def plates(n=8):
    b = icetraj.Batch("3dof", "flat_plate_empirical", n)
    b.set_integration(dt=1e-3, t_max=3.0, gravity=(0.0, -9.80665, 0.0), air_density=1.2)
    b.set_stop_plane(point=(4.0, 0.0, 0.0), normal=(1.0, 0.0, 0.0))
    b.set_plate("square_plate", length=0.1, thickness=0.01, density=917.0)
    b.set_param("damping_z", 1e-4)
    b.set_state("t", 0.0)
    b.set_state("x", np.linspace(0.0, 0.5, n))
    b.set_state("y", 0.0)
    b.set_state("delta", np.linspace(2.0, 3.0, n))
    b.start()
    return b


STATES_3DOF = ["t", "x", "y", "z", "u", "v", "w", "delta", "delta_rate"]


def test_stepping_with_the_host_gives_the_bits_of_one_call():
    air = icetraj.Flowfield.uniform([60.0, 0.0, 0.0])
    once, stepped = plates(), plates()
    once.advance(air, 0.5)
    for k in range(1, 51):
        stepped.advance(air, k * 0.01)
    for name in STATES_3DOF:
        assert np.array_equal(once.get_state(name).view(np.uint64), stepped.get_state(name).view(np.uint64)), name
    assert list(once.status()) == list(stepped.status())
    # on to the stop plane
    stepped.advance(air, 3.0)
    assert set(stepped.status()) == {"crossed"}
    end = stepped.end(0)
    assert end["position"][0] == pytest.approx(4.0, abs=1e-9) and end["boundary"] is None and end["t"] > 0


def test_a_lane_that_strikes_a_wall_names_the_boundary():
    points, types, offsets, conn, floor = box()
    still = icetraj.Flowfield.from_arrays(points, types, offsets, conn, np.zeros_like(points),
                                          boundaries={"floor": floor}, walls=["floor"])
    b = icetraj.Batch("6dof", "flat_plate_6dof", 2)
    b.set_integration(dt=1e-3, t_max=2.0, gravity=(0.0, 0.0, -9.80665))
    b.set_plate("rectangular_plate", length=0.05, breadth=0.03, thickness=0.003)
    for name, value in (("x", [0.4, 0.6]), ("y", 0.5), ("z", 0.5), ("q1", 1.0), ("q2", 0.0), ("q3", 0.0), ("q4", 0.0)):
        b.set_state(name, value)
    b.start()
    b.advance(still, 2.0)
    assert list(b.status()) == ["impact", "impact"] and list(b.status_codes()) == [2, 2]
    end = b.end(1)
    assert end["boundary"] == "floor" and end["position"][2] == pytest.approx(0.0, abs=1e-6)


def test_wrong_calls_are_refused_by_name():
    with pytest.raises(icetraj.InputError, match='model = "5dof": expected one of 3dof, 4dof, 6dof'):
        icetraj.Batch("5dof", "none", 4)
    with pytest.raises(icetraj.InputError, match="flat_plate_empirical: not a model of a 6dof batch"):
        icetraj.Batch("6dof", "flat_plate_empirical", 4)
    b = icetraj.Batch("3dof", "sphere_drag", 4)
    with pytest.raises(icetraj.InputError, match=r"mass: expected shape \(4,\), got \(3,\)"):
        b.set_param("mass", [1.0, 2.0, 3.0])
    with pytest.raises(icetraj.InputError, match="mass: expected a float64 array, got int64"):
        b.set_param("mass", np.ones(4, dtype=np.int64))
    with pytest.raises(icetraj.InputError, match="q1"):
        b.set_state("q1", 1.0)  # a 6-DOF state
    with pytest.raises(icetraj.InputError):
        b.advance(icetraj.Flowfield.uniform([1.0, 0.0, 0.0]), 1.0)  # before start()
    with pytest.raises(icetraj.InputError, match="not C-contiguous"):
        b.set_state("x", np.zeros(8)[::2])
