#include "mesh/block_mesh.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "kernel/error.hpp"
#include "mesh/elements.hpp"

namespace icetraj::mesh {

namespace {

/// Node coordinates along one axis: uniform, or graded geometrically from a first layer at the
/// lower end with the ratio that makes the n layers fill [lo, hi].
std::vector<double> axis(int n, double lo, double hi, double first) {
  std::vector<double> x(std::size_t(n) + 1);
  const double L = hi - lo;
  if (!(first > 0) || first * n >= L) {
    for (int i = 0; i <= n; ++i) x[std::size_t(i)] = lo + L * i / n;
    return x;
  }
  auto total = [&](double g) {
    double s = 0, d = first;
    for (int k = 0; k < n; ++k, d *= g) s += d;
    return s;
  };
  double a = 1, b = 2;
  while (total(b) < L) b *= 2;
  for (int it = 0; it < 200; ++it) {
    const double m = 0.5 * (a + b);
    (total(m) < L ? a : b) = m;
  }
  double d = first, s = lo;
  x[0] = lo;
  for (int k = 0; k < n; ++k, d *= b) x[std::size_t(k) + 1] = s += d;
  x[std::size_t(n)] = hi;
  return x;
}

void addCell(RawMesh& raw, CellType t, std::initializer_list<std::int64_t> nodes) {
  raw.types.push_back(t);
  raw.connectivity.insert(raw.connectivity.end(), nodes.begin(), nodes.end());
  raw.offsets.push_back(std::int64_t(raw.connectivity.size()));
}

void addFace(BoundarySet& b, const std::int64_t* nodes, int n) {
  b.types.push_back(n == 2 ? CellType::Line : (n == 3 ? CellType::Triangle : CellType::Quad));
  b.connectivity.insert(b.connectivity.end(), nodes, nodes + n);
  b.offsets.push_back(std::int64_t(b.connectivity.size()));
}

}  // namespace

RawMesh blockMesh(const BlockSpec& s) {
  ICETRAJ_CHECK(s.nx > 0 && s.ny > 0 && s.nz > 0, "blockMesh: nx, ny, nz must be > 0");
  RawMesh raw;
  raw.source = "block mesh";
  raw.dimension = 3;
  const int nx = s.nx, ny = s.ny, nz = s.nz;
  const std::vector<double> xs = axis(nx, s.lower[0], s.upper[0], 0);
  const std::vector<double> ys = axis(ny, s.lower[1], s.upper[1], 0);
  const std::vector<double> zs = axis(nz, s.lower[2], s.upper[2], s.first_layer);
  const std::int64_t sx = nx + 1, sxy = sx * (ny + 1), ngrid = sxy * (nz + 1);
  auto gid = [&](int i, int j, int k) { return std::int64_t(i) + sx * j + sxy * k; };
  std::mt19937_64 rng(s.seed);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  raw.points.resize(std::size_t(3 * ngrid));
  auto local = [](const std::vector<double>& v, int i) {
    const int n = int(v.size()) - 1;
    double d = 1e300;
    if (i > 0) d = std::min(d, v[std::size_t(i)] - v[std::size_t(i) - 1]);
    if (i < n) d = std::min(d, v[std::size_t(i) + 1] - v[std::size_t(i)]);
    return d;
  };
  for (int k = 0; k <= nz; ++k)
    for (int j = 0; j <= ny; ++j)
      for (int i = 0; i <= nx; ++i) {
        double* p = &raw.points[std::size_t(3 * gid(i, j, k))];
        p[0] = xs[std::size_t(i)];
        p[1] = ys[std::size_t(j)];
        p[2] = zs[std::size_t(k)];
        if (s.jitter > 0) {
          // tangential only on the block faces, so that they stay planar
          if (i > 0 && i < nx) p[0] += s.jitter * local(xs, i) * U(rng);
          if (j > 0 && j < ny) p[1] += s.jitter * local(ys, j) * U(rng);
          if (k > 0 && k < nz) p[2] += s.jitter * local(zs, k) * U(rng);
        }
      }
  auto kindOf = [&](int i) {
    switch (s.mix) {
      case BlockMix::Hexahedra: return 0;
      case BlockMix::Pyramids: return 1;
      case BlockMix::Wedges: return 2;
      case BlockMix::Tetrahedra: return 3;
      case BlockMix::Mixed: break;
    }
    return (i / std::max(1, s.slab_width)) % 4;
  };
  const elements::FaceTable& hf = elements::faces(CellType::Hexahedron);
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const std::int64_t c[8] = {
            gid(i, j, k),     gid(i + 1, j, k),     gid(i + 1, j + 1, k),     gid(i, j + 1, k),
            gid(i, j, k + 1), gid(i + 1, j, k + 1), gid(i + 1, j + 1, k + 1), gid(i, j + 1, k + 1)};
        const int kind = kindOf(i);
        if (kind == 0) {
          addCell(raw, CellType::Hexahedron, {c[0], c[1], c[2], c[3], c[4], c[5], c[6], c[7]});
          continue;
        }
        if (kind == 2) {
          addCell(raw, CellType::Wedge, {c[0], c[2], c[1], c[4], c[6], c[5]});
          addCell(raw, CellType::Wedge, {c[0], c[3], c[2], c[4], c[7], c[6]});
          continue;
        }
        // pyramids (and their halves) around a centre node
        const std::int64_t apex = std::int64_t(raw.points.size() / 3);
        double g[3] = {0, 0, 0};
        for (int v = 0; v < 8; ++v)
          for (int a = 0; a < 3; ++a) g[a] += raw.points[std::size_t(3 * c[v] + a)] / 8;
        raw.points.insert(raw.points.end(), g, g + 3);
        for (int f = 0; f < 6; ++f) {
          const std::int8_t* fn = hf.node[f];
          // the outward face reversed: the pyramid base's normal points at the apex
          std::int64_t b[4] = {c[fn[0]], c[fn[3]], c[fn[2]], c[fn[1]]};
          bool split = kind == 3;
          if (split && s.mix == BlockMix::Mixed) {
            // keep the pyramid against a hexahedron of another kind (faces 0, 1: x-low, x-high)
            if (f == 0 && i > 0 && kindOf(i - 1) != 3) split = false;
            if (f == 1 && i + 1 < nx && kindOf(i + 1) != 3) split = false;
          }
          if (!split) {
            addCell(raw, CellType::Pyramid, {b[0], b[1], b[2], b[3], apex});
            continue;
          }
          // both cells sharing the face cut it along the diagonal through its smallest node id
          const int m = int(std::min_element(b, b + 4) - b);
          const std::int64_t r[4] = {b[m], b[(m + 1) % 4], b[(m + 2) % 4], b[(m + 3) % 4]};
          addCell(raw, CellType::Tetra, {r[0], r[1], r[2], apex});
          addCell(raw, CellType::Tetra, {r[0], r[2], r[3], apex});
        }
      }
  // boundary sets: faces whose nodes all lie on one side of the block
  BoundarySet wall{"wall", {}, {0}, {}}, far{"farfield", {}, {0}, {}};
  const std::size_t nc = raw.types.size();
  for (std::size_t cc = 0; cc < nc; ++cc) {
    const elements::FaceTable& ft = elements::faces(raw.types[cc]);
    const std::int64_t* cn = raw.connectivity.data() + raw.offsets[cc];
    for (int f = 0; f < ft.count; ++f) {
      std::int64_t fn[4];
      bool grid = true;
      int side_mask = 0x3f;
      for (int v = 0; v < ft.size[f]; ++v) {
        fn[v] = cn[ft.node[f][v]];
        if (fn[v] >= ngrid) {
          grid = false;
          break;
        }
        const int i = int(fn[v] % sx), j = int((fn[v] / sx) % (ny + 1)), k = int(fn[v] / sxy);
        const int m = (i == 0 ? 1 : 0) | (i == nx ? 2 : 0) | (j == 0 ? 4 : 0) | (j == ny ? 8 : 0) | (k == 0 ? 16 : 0) |
                      (k == nz ? 32 : 0);
        side_mask &= m;
      }
      if (!grid || side_mask == 0) continue;
      addFace(side_mask & 16 ? wall : far, fn, ft.size[f]);
    }
  }
  raw.boundaries.push_back(std::move(wall));
  raw.boundaries.push_back(std::move(far));
  return raw;
}

RawMesh planarMesh(int nx, int ny, const Vec3& lower, const Vec3& upper, double jitter, std::uint64_t seed) {
  ICETRAJ_CHECK(nx > 0 && ny > 0, "planarMesh: nx, ny must be > 0");
  RawMesh raw;
  raw.source = "planar mesh";
  raw.dimension = 2;
  const std::int64_t sx = nx + 1;
  auto gid = [&](int i, int j) { return std::int64_t(i) + sx * j; };
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  const double dx = (upper[0] - lower[0]) / nx, dy = (upper[1] - lower[1]) / ny;
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) {
      double x = lower[0] + dx * i, y = lower[1] + dy * j;
      if (i > 0 && i < nx) x += jitter * dx * U(rng);
      if (j > 0 && j < ny) y += jitter * dy * U(rng);
      raw.points.insert(raw.points.end(), {x, y, 0.0});
    }
  std::bernoulli_distribution coin(0.5);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const std::int64_t a = gid(i, j), b = gid(i + 1, j), c = gid(i + 1, j + 1), d = gid(i, j + 1);
      if (coin(rng)) {
        addCell(raw, CellType::Quad, {a, b, c, d});
      } else if (coin(rng)) {
        addCell(raw, CellType::Triangle, {a, b, c});
        addCell(raw, CellType::Triangle, {a, c, d});
      } else {
        addCell(raw, CellType::Triangle, {a, b, d});
        addCell(raw, CellType::Triangle, {b, c, d});
      }
    }
  BoundarySet wall{"wall", {}, {0}, {}}, far{"farfield", {}, {0}, {}};
  for (int i = 0; i < nx; ++i) {
    const std::int64_t lo[2] = {gid(i, 0), gid(i + 1, 0)}, hi[2] = {gid(i, ny), gid(i + 1, ny)};
    addFace(wall, lo, 2);
    addFace(far, hi, 2);
  }
  for (int j = 0; j < ny; ++j) {
    const std::int64_t l[2] = {gid(0, j), gid(0, j + 1)}, r[2] = {gid(nx, j), gid(nx, j + 1)};
    addFace(far, l, 2);
    addFace(far, r, 2);
  }
  raw.boundaries.push_back(std::move(wall));
  raw.boundaries.push_back(std::move(far));
  return raw;
}

void addLinearField(RawMesh& raw, const std::string& name, int components, const double* a, const double (*G)[3],
                    bool cell) {
  Field f;
  f.components = components;
  auto eval = [&](const double* p) {
    for (int k = 0; k < components; ++k) f.values.push_back(a[k] + G[k][0] * p[0] + G[k][1] * p[1] + G[k][2] * p[2]);
  };
  if (!cell) {
    for (std::size_t n = 0; n < raw.points.size() / 3; ++n) eval(&raw.points[3 * n]);
    raw.point_data[name] = std::move(f);
    return;
  }
  for (std::size_t c = 0; c < raw.types.size(); ++c) {
    double g[3] = {0, 0, 0};
    const std::int64_t a0 = raw.offsets[c], a1 = raw.offsets[c + 1];
    for (std::int64_t i = a0; i < a1; ++i)
      for (int k = 0; k < 3; ++k)
        g[k] += raw.points[std::size_t(3 * raw.connectivity[std::size_t(i)] + k)] / double(a1 - a0);
    eval(g);
  }
  raw.cell_data[name] = std::move(f);
}

}  // namespace icetraj::mesh
