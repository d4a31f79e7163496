"""Batches: fragments of one model stepped together to a host's times through a Flowfield."""
import numpy as np

from . import _core
from ._arrays import column, floats


class Batch:
    """n fragments of one model ("3dof", "4dof", "6dof") and aerodynamic model
    ("flat_plate_empirical" for 3/4-DOF, "flat_plate_6dof" for 6-DOF, "sphere_drag", "none").

    Parameters (set_param, set_plate) take effect at start(); states (set_state) may be set at any
    time. advance(field, t_end) steps every active lane by whole steps of dt up to t_end: a host that
    calls it once per time step gets the bits of one call over the whole interval.
    """

    def __init__(self, model, aero, n):
        self._impl = _core.Batch(model, aero, int(n))

    @property
    def size(self):
        return self._impl.size

    def __len__(self):
        return self._impl.size

    @property
    def model(self):
        return self._impl.model

    @property
    def aero(self):
        return self._impl.aero

    def set_integration(self, dt=1e-4, t_max=5.0, gravity=(0.0, -9.80665, 0.0), air_density=1.225):
        """The RK4 step dt (s), t_max (s), gravity (m/s^2), the air density where the field gives
        none (kg/m^3)."""
        self._impl.set_integration(float(dt), float(t_max), list(floats(gravity).reshape(-1)), float(air_density))

    def set_stop_plane(self, point, normal):
        """A lane that crosses the plane (point, normal; m) ends with status "crossed"."""
        self._impl.set_stop_plane(list(floats(point).reshape(-1)), list(floats(normal).reshape(-1)))

    def set_param(self, name, values):
        """A parameter for every lane (a number, or one value per lane): "mass" (kg), "ixx" "iyy"
        "izz" "ixy" "iyz" "ixz" (kg m^2), "area" (m^2), "chord" (m), "damping_x" "damping_y"
        "damping_z" (N m s), "lift_factor", "drag_factor", "air_density" (kg/m^3, 0: the batch's)."""
        self._impl.set_param(name, column(values, self.size))

    def set_plate(self, shape, length, thickness, density=917.0, breadth=0.0):
        """Mass, inertia, area and chord of a plate for every lane: shape "square_plate" or
        "rectangular_plate", length, thickness, breadth (m), density (kg/m^3)."""
        self._impl.set_plate(shape, float(length), float(breadth), float(thickness), float(density))

    def set_state(self, name, values):
        """A state for every lane (a number, or one value per lane): "t" (s), "x" "y" "z" (m),
        "u" "v" "w" (m/s); 3/4-DOF "delta" (rad), "delta_rate" (rad/s); 6-DOF "q1".."q4" (unit
        quaternion, scalar first), "p" "q" "r" (rad/s)."""
        self._impl.set_state(name, column(values, self.size))

    def get_state(self, name):
        """A state of every lane, as a new float64 array."""
        return self._impl.get_state(name)

    def start(self):
        """Every lane active from its state and time, with the parameters set."""
        self._impl.start()

    def advance(self, field, t_end):
        """Steps every active lane to t_end (s) through field (a Flowfield), GIL released."""
        self._impl.advance(field._impl, float(t_end))

    def status_codes(self):
        """Every lane's status code (int32: 0 active, 1 crossed, 2 impact, 3 left_domain, 4 timeout,
        5 failed)."""
        return self._impl.status_codes()

    def status(self):
        """Every lane's status by name ("active", "crossed", ...), as samples.csv writes it."""
        return np.array(_core.STATUS_NAMES, dtype=str)[self.status_codes()]

    def end(self, lane):
        """Where a lane that is no longer active ended: dict t (s), position (m), velocity (m/s),
        boundary (an impact's boundary name, else None)."""
        t, position, velocity, boundary = self._impl.end(int(lane))
        return {"t": t, "position": np.array(position), "velocity": np.array(velocity), "boundary": boundary}

    def __repr__(self):
        return f"<icetraj.Batch {self.size} lanes, {self.model}, {self.aero}>"
