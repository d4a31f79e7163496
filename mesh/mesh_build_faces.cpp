// buildMesh()'s face phases (mesh/detail/mesh_build.hpp): which cells share each face, the hull,
// the boundary sets' names on the hull faces, and which boundaries are walls.
#include <algorithm>
#include <cctype>
#include <limits>
#include <memory>

#include "mesh/detail/mesh_build.hpp"
#include "mesh/elements.hpp"

namespace icetraj::mesh {

namespace {

using detail::FaceEntry;

constexpr std::int32_t kUnusedSlot = std::numeric_limits<std::int32_t>::min();
constexpr std::int32_t kNoNode = std::numeric_limits<std::int32_t>::max();

std::string lower(std::string s) {
  for (char& ch : s) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  return s;
}

inline bool keyLess(const FaceEntry& a, const FaceEntry& b) {
  // Node ids are >= 0, so (key[0], key[1]) and (key[2], key[3]) packed into 64 bits compare in order.
  const auto hi = [](const FaceEntry& e) { return std::uint64_t(std::uint32_t(e.key[0])) << 32 | std::uint32_t(e.key[1]); };
  const auto lo = [](const FaceEntry& e) { return std::uint64_t(std::uint32_t(e.key[2])) << 32 | std::uint32_t(e.key[3]); };
  const std::uint64_t ha = hi(a), hb = hi(b);
  return ha != hb ? ha < hb : lo(a) < lo(b);
}
bool keyEqual(const FaceEntry& a, const FaceEntry& b) {
  return a.key[0] == b.key[0] && a.key[1] == b.key[1] && a.key[2] == b.key[2] && a.key[3] == b.key[3];
}
// (key, cell, local face): the order a bucket's faces are matched in
bool faceLess(const FaceEntry& x, const FaceEntry& y) {
  if (keyLess(x, y)) return true;
  if (keyLess(y, x)) return false;
  return x.cell != y.cell ? x.cell < y.cell : x.local < y.local;
}

void makeKey(const std::int32_t* nodes, int n, std::int32_t* key) {
  for (int i = 0; i < 4; ++i) key[i] = i < n ? nodes[i] : kNoNode;
  // A sorting network for the four ids (std::sort on 4 elements is a call and a loop per face).
  const auto order = [&](int i, int j) {
    if (key[j] < key[i]) std::swap(key[i], key[j]);
  };
  order(0, 1), order(2, 3), order(0, 2), order(1, 3), order(1, 2);
}

/// Every cell's faces with their keys, in cell order (first_face[c]: cell c's first).
std::unique_ptr<FaceEntry[]> cellFaces(const UnstructuredMesh& m, const std::vector<std::size_t>& first_face) {
  const std::size_t nc = std::size_t(m.cellCount());
  // (not zero-filled: every entry is written, each page first by the thread that fills it)
  std::unique_ptr<FaceEntry[]> face(new FaceEntry[first_face[nc]]);
#pragma omp parallel for schedule(static)
  for (std::int64_t ci = 0; ci < std::int64_t(nc); ++ci) {
    const std::int32_t c = std::int32_t(ci);
    std::int32_t fn[4];
    for (int f = 0; f < elements::faces(m.cellType(c)).count; ++f) {
      FaceEntry& e = face[first_face[std::size_t(c)] + std::size_t(f)];
      makeKey(fn, m.faceNodes(c, f, fn), e.key);
      e.cell = c;
      e.local = f;
    }
  }
  return face;
}

/// The faces bucketed by their smallest node (a counting sort): bucket n is
/// in_bucket[bucket[n] .. bucket[n + 1]).
std::unique_ptr<std::uint32_t[]> bucketBySmallestNode(const FaceEntry* face, std::size_t nf, std::size_t nn,
                                                      std::vector<std::size_t>& bucket) {
  bucket.assign(nn + 1, 0);
  for (std::size_t i = 0; i < nf; ++i) ++bucket[std::size_t(face[i].key[0]) + 1];
  for (std::size_t n = 0; n < nn; ++n) bucket[n + 1] += bucket[n];
  std::unique_ptr<std::uint32_t[]> in_bucket(new std::uint32_t[nf]);
  std::vector<std::size_t> fill(bucket.begin(), bucket.end() - 1);
  for (std::size_t i = 0; i < nf; ++i) in_bucket[fill[std::size_t(face[i].key[0])]++] = std::uint32_t(i);
  return in_bucket;
}

}  // namespace

namespace detail {

// ---- face adjacency ----------------------------------------------------------------------------------

// Every cell's faces, bucketed by their smallest node (equal faces share a bucket, of about twenty
// faces), each bucket then sorted by (key, cell, local face) and matched on all threads. (One sort
// of all the faces was 40% of loading a 1.4M-cell mesh.) Which cells share a face, the hull and any
// message do not depend on the thread count.
void MeshBuild::matchFaces() {
  m.nbr_.assign(nc * UnstructuredMesh::kFaceSlots, kUnusedSlot);
  std::vector<std::size_t> first_face(nc + 1, 0);
  for (std::size_t c = 0; c < nc; ++c) first_face[c + 1] = first_face[c] + std::size_t(elements::faces(m.type_[c]).count);
  const std::size_t nf = first_face[nc];
  if (nf >= std::size_t(std::numeric_limits<std::uint32_t>::max())) fail("more than 2^32 - 1 cell faces");
  const std::unique_ptr<FaceEntry[]> face = cellFaces(m, first_face);
  std::vector<std::size_t> bucket;
  const std::unique_ptr<std::uint32_t[]> in_bucket = bucketBySmallestNode(face.get(), nf, nn, bucket);
  std::vector<FaceEntry> shared_too_often;  // the first (lowest-key) face of more than two cells, and its cells
#pragma omp parallel
  {
    std::vector<FaceEntry> local_hull, local_bad, group;
#pragma omp for schedule(dynamic, 1024) nowait
    for (std::int64_t ni = 0; ni < std::int64_t(nn); ++ni) {
      const std::size_t b0 = bucket[std::size_t(ni)], b1 = bucket[std::size_t(ni) + 1];
      if (b0 == b1) continue;
      group.clear();
      for (std::size_t k = b0; k < b1; ++k) group.push_back(face[in_bucket[k]]);
      std::sort(group.begin(), group.end(), faceLess);
      for (std::size_t i = 0; i < group.size();) {
        std::size_t j = i + 1;
        while (j < group.size() && keyEqual(group[i], group[j])) ++j;
        if (j - i == 1) {
          local_hull.push_back(group[i]);
        } else if (j - i == 2) {
          m.nbr_[std::size_t(group[i].cell) * UnstructuredMesh::kFaceSlots + group[i].local] = group[i + 1].cell;
          m.nbr_[std::size_t(group[i + 1].cell) * UnstructuredMesh::kFaceSlots + group[i + 1].local] = group[i].cell;
        } else if (local_bad.empty() || keyLess(group[i], local_bad.front())) {
          local_bad.assign(group.begin() + std::ptrdiff_t(i), group.begin() + std::ptrdiff_t(j));
        }
        i = j;
      }
    }
#pragma omp critical(icetraj_mesh_faces)
    {
      hull.insert(hull.end(), local_hull.begin(), local_hull.end());
      if (!local_bad.empty() && (shared_too_often.empty() || keyLess(local_bad.front(), shared_too_often.front())))
        shared_too_often.swap(local_bad);
    }
  }
  if (!shared_too_often.empty()) reportSharedFace(shared_too_often);
  // (hull faces have distinct keys: sorted by key, whatever order the threads appended them in)
  std::sort(hull.begin(), hull.end(), [](const FaceEntry& x, const FaceEntry& y) { return keyLess(x, y); });
}

// The face of more than two cells, named as in the file (both were renumbered): the cells by their
// file ids, the nodes by their indices there, each in increasing order.
void MeshBuild::reportSharedFace(const std::vector<FaceEntry>& g) const {
  std::vector<std::pair<std::int64_t, CellType>> named;
  for (const FaceEntry& e : g) named.push_back({m.fileCellId(e.cell), m.type_[std::size_t(e.cell)]});
  std::sort(named.begin(), named.end());
  std::string cells;
  for (std::size_t k = 0; k < named.size(); ++k)
    cells += (k > 0 ? ", " : "") + std::string("cell ") + std::to_string(named[k].first) + " (" +
             toString(named[k].second) + ")";
  std::vector<std::int32_t> file_node(nn);
  for (std::size_t n = 0; n < nn; ++n) file_node[node_new.empty() ? n : std::size_t(node_new[n])] = std::int32_t(n);
  std::vector<std::int32_t> face_nodes;
  for (int k = 0; k < 4 && g[0].key[k] != kNoNode; ++k) face_nodes.push_back(file_node[std::size_t(g[0].key[k])]);
  std::sort(face_nodes.begin(), face_nodes.end());
  std::string nodes;
  for (std::size_t k = 0; k < face_nodes.size(); ++k) {
    if (k > 0) nodes += ' ';
    nodes += std::to_string(face_nodes[k]);
  }
  fail("the face with nodes " + nodes + " is shared by " + std::to_string(g.size()) + " cells (" + cells +
       "): the mesh is not a manifold");
}

// ---- boundary names ------------------------------------------------------------------------------------

void MeshBuild::nameHullFaces() {
  std::vector<std::int32_t> hull_tag(hull.size(), -1);
  tagBoundarySets(hull_tag);
  writeHullNeighbours(hull_tag);
  m.boundary_faces_.assign(std::size_t(m.boundaryCount()), 0);
  for (std::size_t c = 0; c < nc; ++c) {
    const int fc = elements::faces(m.type_[c]).count;
    for (int f = 0; f < fc; ++f) {
      const std::int32_t nb = m.nbr_[c * UnstructuredMesh::kFaceSlots + f];
      if (nb < 0) ++m.boundary_faces_[std::size_t(-1 - nb)];
    }
  }
}

// Each boundary set's faces found on the hull and tagged with the set's boundary (a face off the
// hull, or one another set already tagged, counted for a warning).
void MeshBuild::tagBoundarySets(std::vector<std::int32_t>& hull_tag) {
  std::int32_t fn[4];
  std::int64_t off_hull = 0, twice = 0;
  std::string off_hull_set, twice_set;
  for (const BoundarySet& bs : raw.boundaries) {
    int b = m.findBoundary(bs.name);
    if (b < 0) {
      b = m.boundaryCount();
      m.boundary_names_.push_back(bs.name);
    }
    const std::size_t nf = bs.types.size();
    if (bs.offsets.size() != nf + 1 || bs.offsets.front() != 0 ||
        bs.offsets.back() != std::int64_t(bs.connectivity.size()))
      fail("boundary \"" + bs.name + "\": offsets do not match its " + std::to_string(nf) + " faces");
    for (std::size_t f = 0; f < nf; ++f) {
      const CellType ft = bs.types[f];
      const bool ok = dim == 2 ? ft == CellType::Line : (ft == CellType::Triangle || ft == CellType::Quad);
      const std::int64_t a = bs.offsets[f], e = bs.offsets[f + 1];
      if (!ok || e - a != nodeCount(ft))
        fail("boundary \"" + bs.name + "\" face " + std::to_string(f) + ": a " + toString(ft) + " with " +
             std::to_string(e - a) + " nodes cannot bound a " + std::to_string(dim) + "D mesh");
      for (std::int64_t i = a; i < e; ++i) {
        if (bs.connectivity[i] < 0 || bs.connectivity[i] >= std::int64_t(nn))
          fail("boundary \"" + bs.name + "\" face " + std::to_string(f) + " references node " +
               std::to_string(bs.connectivity[i]) + ", out of range [0, " + std::to_string(nn) + ")");
        fn[i - a] = newNode(bs.connectivity[i]);
      }
      FaceEntry key;
      makeKey(fn, int(e - a), key.key);
      auto it = std::lower_bound(hull.begin(), hull.end(), key, [](const FaceEntry& x, const FaceEntry& y) { return keyLess(x, y); });
      if (it == hull.end() || !keyEqual(*it, key)) {
        if (off_hull++ == 0) off_hull_set = bs.name;
        continue;
      }
      std::int32_t& tag = hull_tag[std::size_t(it - hull.begin())];
      if (tag >= 0 && tag != b) {
        if (twice++ == 0) twice_set = bs.name;
        continue;
      }
      tag = b;
    }
  }
  if (off_hull)
    m.warnings_.push_back(src + ": " + std::to_string(off_hull) + " boundary face(s) (first in \"" + off_hull_set +
                          "\") are not on the mesh hull; ignored");
  if (twice)
    m.warnings_.push_back(src + ": " + std::to_string(twice) + " boundary face(s) (first in \"" + twice_set +
                          "\") already belong to another boundary; the first one is kept");
}

// Hull faces point to their boundary (-1 - b); those no set names go to boundary "boundary".
void MeshBuild::writeHullNeighbours(const std::vector<std::int32_t>& hull_tag) {
  int unnamed = -1;
  for (std::size_t i = 0; i < hull.size(); ++i) {
    std::int32_t b = hull_tag[i];
    if (b < 0) {
      if (unnamed < 0) {
        unnamed = m.findBoundary("boundary");
        if (unnamed < 0) {
          unnamed = m.boundaryCount();
          m.boundary_names_.push_back("boundary");
        }
      }
      b = unnamed;
    }
    m.nbr_[std::size_t(hull[i].cell) * UnstructuredMesh::kFaceSlots + hull[i].local] = -1 - b;
  }
}

// ---- walls -----------------------------------------------------------------------------------------------

// MeshOptions::walls by name, or by the default rule its comment gives.
void MeshBuild::markWalls() {
  m.boundary_wall_.assign(std::size_t(m.boundaryCount()), 0);
  if (!opt.walls.empty() || !opt.default_walls) {
    for (const std::string& w : opt.walls) {
      const int b = m.findBoundary(w);
      if (b < 0) fail("walls: no boundary named \"" + w + "\" (boundaries: " + joinNames(m.boundary_names_) + ")");
      m.boundary_wall_[std::size_t(b)] = 1;
    }
    return;
  }
  bool any_wall_name = false;
  for (const std::string& n : m.boundary_names_) any_wall_name = any_wall_name || lower(n).find("wall") != std::string::npos;
  static const char* const kOpen[] = {"farfield", "far_field", "far-field",  "inlet",    "outlet",
                                      "inflow",   "outflow",   "freestream", "symmetry", "periodic"};
  for (int b = 0; b < m.boundaryCount(); ++b) {
    const std::string n = lower(m.boundary_names_[std::size_t(b)]);
    bool wall;
    if (any_wall_name) {
      wall = n.find("wall") != std::string::npos;
    } else {
      wall = m.boundary_names_[std::size_t(b)] != "boundary";
      for (const char* o : kOpen) wall = wall && n.find(o) == std::string::npos;
    }
    m.boundary_wall_[std::size_t(b)] = wall ? 1 : 0;
  }
}

}  // namespace detail

}  // namespace icetraj::mesh
