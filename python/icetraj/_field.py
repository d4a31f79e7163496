"""Flowfields: uniform, read from a CFD file, or built from a host's arrays; sampled at many points
and given new node velocities in place between a host's time steps."""
import os

import numpy as np

from . import _core
from ._arrays import floats, ints
from ._core import InputError


class Flowfield:
    """The air that batches fly through and that sample() gives (m, m/s, kg/m^3).

    Threads: sample() and Batch.advance() release the GIL; several threads may sample or advance
    through one field at once, as long as none calls set_velocity or set_density meanwhile.
    """

    def __init__(self, impl):
        self._impl = impl

    @classmethod
    def uniform(cls, velocity):
        """The same velocity (3 values, m/s) everywhere."""
        return cls(_core.Field.uniform(list(np.asarray(velocity, dtype=np.float64).reshape(-1))))

    @classmethod
    def read(cls, path, velocity="U", *, length_unit=None, velocity_unit=None, length_scale=None,
             velocity_scale=None):
        """A CFD file any reader takes (.vtu .vtk .msh .su2 .cgns, Tecplot ASCII).

        velocity       the velocity field's name, or three scalar fields ("Ux,Uy,Uz" or a list)
        length_unit    the file's length unit as a case file writes it ("in", "ft"; default m), or
        length_scale   metres per file unit
        velocity_unit  the file's velocity unit ("ft/s", "kt"; default m/s), or
        velocity_scale m/s per file unit
        Walls: the boundaries docs/case_files.md's default rule names.
        """
        if not isinstance(velocity, str):
            velocity = ",".join(velocity)
        return cls(_core.Field.read(os.fspath(path), velocity, length_scale, velocity_scale, length_unit,
                                    velocity_unit))

    @classmethod
    def from_arrays(cls, points, cell_types, offsets, connectivity, velocity, density=None, boundaries=None,
                    walls=(), outside="stop", freestream=None, dimension=None):
        """A mesh from arrays (read in place where they are float64 / int64 and C-contiguous).

        points        (n, 3) node coordinates, m (z = 0 in 2D)
        cell_types    (c,) VTK type ids: 5 triangle, 9 quad (2D); 10 tetra, 12 hexahedron,
                      13 wedge, 14 pyramid (3D)
        offsets       (c + 1,) from 0: cell i's nodes are connectivity[offsets[i]:offsets[i+1]]
        connectivity  node indices, 0-based
        velocity      (n, 3) node velocity, m/s
        density       (n,) node density, kg/m^3 (optional: the batch's air density)
        boundaries    {name: (types, offsets, connectivity)} boundary faces (3 lines in 2D;
                      5 triangles, 9 quads in 3D)
        walls         the names of the boundaries fragments strike (the others are open)
        outside       "stop" (lanes end, left_domain; sampling gives NaN) or "freestream"
        freestream    (3,) m/s, with outside="freestream"
        dimension     2 or 3 (default: 2 when every cell is a triangle or quad)
        """
        boundaries = dict(boundaries or {})
        walls = [walls] if isinstance(walls, str) else list(walls)
        for name in walls:
            if name not in boundaries:
                raise InputError(f"walls: {name!r} is not one of the boundaries ({', '.join(boundaries) or 'none'})")
        if outside not in ("stop", "freestream"):
            raise InputError(f'outside = {outside!r}: expected "stop" or "freestream"')
        if dimension is None:
            t = np.asarray(cell_types)
            dimension = 2 if t.size and np.isin(t, (5, 9)).all() else 3
        faces = [(str(name), name in walls, ints(f[0]), ints(f[1]), ints(f[2])) for name, f in boundaries.items()]
        return cls(_core.Field.from_arrays(
            int(dimension), floats(points), ints(cell_types), ints(offsets), ints(connectivity), floats(velocity),
            None if density is None else floats(density), faces, outside == "freestream",
            None if freestream is None else list(np.asarray(freestream, dtype=np.float64).reshape(-1))))

    def sample(self, points):
        """The velocity at (N, 3) points: (velocity (N, 3) m/s, cell (N,) int64). Outside the mesh or
        behind a wall: NaN (the freestream with outside="freestream") and cell -1."""
        return self._impl.sample(floats(points))

    def set_velocity(self, u):
        """Replaces the node velocity in place ((n, 3) m/s, the nodes' order as given; (3,) for a
        uniform field): the mesh and its locator are kept."""
        self._impl.set_velocity(floats(u))

    def set_density(self, rho):
        """Replaces (or adds) the node density ((n,) kg/m^3, > 0). Mesh fields only."""
        self._impl.set_density(floats(rho))

    @property
    def node_count(self):
        return self._impl.node_count

    @property
    def cell_count(self):
        return self._impl.cell_count

    @property
    def dimension(self):
        return self._impl.dimension

    @property
    def boundary_names(self):
        return list(self._impl.boundary_names)

    def __repr__(self):
        if not self.node_count:
            return "<icetraj.Flowfield uniform>"
        return f"<icetraj.Flowfield {self.dimension}D, {self.node_count} nodes, {self.cell_count} cells>"
