#include <octomap/AbstractOcTree.h>
#include <octomap/OcTree.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <utility>

#include "pm/field/edt.hpp"
#include "pm/field/grid3d.hpp"
#include "pm/io/error.hpp"
#include "pm/io/octomap_file.hpp"
#include "pm/mapbuild/build.hpp"
#include "pm/mapbuild/octomap_build.hpp"
#include "pm/mapbuild/octree_stream.hpp"

namespace pm::mapbuild {
namespace {

using pm::io::InputError;

std::string num(double v) {
  std::ostringstream o;
  o.precision(10);
  o << v;
  return o.str();
}

std::string fixed2(double v) {
  std::ostringstream o;
  o.setf(std::ios::fixed);
  o.precision(2);
  o << v;
  return o.str();
}

std::string mb(double bytes) {
  std::ostringstream o;
  o.setf(std::ios::fixed);
  o.precision(0);
  o << std::ceil(bytes / (1 << 20));
  return o.str();
}

std::unique_ptr<octomap::OcTree> readTree(const std::string& path) {
  pm::io::requireFile(path);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "", "cannot open the file for reading");
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const pm::io::OctoMapFileInfo h = pm::io::checkOctoMapFile(bytes, path);
  checkHeaderReadsAlike(bytes, h, path);  // as the stream: the same tree from the same bytes
  std::istringstream s(bytes);
  // The OctoMap library reports progress on std::cout / std::cerr; keep the tool's
  // output to what it says itself.
  struct Quiet {
    std::streambuf* out = std::cout.rdbuf(nullptr);
    std::streambuf* err = std::cerr.rdbuf(nullptr);
    ~Quiet() {
      std::cout.rdbuf(out);
      std::cerr.rdbuf(err);
    }
  } quiet;
  if (h.binary) {
    auto tree = std::make_unique<octomap::OcTree>(h.resolution);
    if (!tree->readBinary(s)) throw InputError(path, "", "the OctoMap library could not read it");
    return tree;
  }
  std::unique_ptr<octomap::AbstractOcTree> any(octomap::AbstractOcTree::read(s));
  auto* tree = dynamic_cast<octomap::OcTree*>(any.get());
  if (!tree) throw InputError(path, "", "the OctoMap library could not read it as an OcTree");
  // The checked downcast above says what the released pointer is.
  return std::unique_ptr<octomap::OcTree>(static_cast<octomap::OcTree*>(any.release()));
}

// Target cells whose centre lies in [c - half, c + half) along one axis (at least the cell
// holding c, so a voxel smaller than a cell is not lost), clamped to [0, n).
bool cellRange(double c, double half, double origin, double res, int n, int* lo, int* hi) {
  *lo = static_cast<int>(std::ceil((c - half - origin) / res - 0.5 - 1e-9));
  *hi = static_cast<int>(std::ceil((c + half - origin) / res - 0.5 - 1e-9)) - 1;
  if (*lo > *hi) *lo = *hi = static_cast<int>(std::floor((c - origin) / res));
  *lo = std::max(*lo, 0);
  *hi = std::min(*hi, n - 1);
  return *lo <= *hi;
}

void checkOctoMapParams(const BuildParams& p) {
  const OctoMapParams& o = p.octomap;
  if (!(p.d_max_m > 0) || !std::isfinite(p.d_max_m)) {
    throw std::invalid_argument("d_max must be > 0, got " + num(p.d_max_m));
  }
  if (!std::isfinite(o.z_min_m)) throw std::invalid_argument("--z-min must be a number");
  if (!std::isnan(o.z_max_m) && !(o.z_max_m > o.z_min_m)) {
    throw std::invalid_argument("--z-max (" + num(o.z_max_m) + ") must be above --z-min (" +
                                num(o.z_min_m) + ")");
  }
  if (!(o.robot_z_max_m > o.robot_z_min_m) || !(o.robot_radius_m >= 0)) {
    throw std::invalid_argument("the robot's body slice must have robot_z_max > robot_z_min "
                                "and a radius >= 0");
  }
}

// The map's extent and the band [z_lo, z_hi] the field covers.
struct Extent {
  double mnx, mny, mnz, mxx, mxy, mxz;
  double z_lo, z_hi;
};

// The extent as the library's getMetricMin/Max give it (calcMinMax over every leaf, free
// and occupied), for a reader that has no tree.
struct Bounds {
  double mn[3] = {1e300, 1e300, 1e300};
  double mx[3] = {-1e300, -1e300, -1e300};
  void add(const OctreeLeaf& l) {
    const double half = l.size / 2.0;
    const double c[3] = {l.x, l.y, l.z};
    for (int a = 0; a < 3; ++a) {
      const double lo = c[a] - half;  // calcMinMax's own arithmetic: lo, then lo + size
      mn[a] = std::min(mn[a], lo);
      mx[a] = std::max(mx[a], lo + l.size);
    }
  }
};

Extent extentOf(const double mn[3], const double mx[3], std::size_t nodes,
                const OctoMapParams& o, const std::string& path) {
  Extent e{mn[0], mn[1], mn[2], mx[0], mx[1], mx[2], 0.0, 0.0};
  if (nodes == 0 || !(e.mxx > e.mnx)) throw InputError(path, "", "the OctoMap is empty");
  e.z_lo = o.z_min_m;
  e.z_hi = std::isnan(o.z_max_m) ? e.mxz : o.z_max_m;
  if (!(e.z_hi > e.z_lo)) {
    throw InputError(path, "",
                     "the band z " + num(e.z_lo) + " .. " + num(e.z_hi) +
                         " m is empty: the map's top is at z = " + num(e.mxz) + " m");
  }
  return e;
}

Extent extentOf(const octomap::OcTree& tree, const OctoMapParams& o, const std::string& path) {
  double mn[3], mx[3];
  tree.getMetricMin(mn[0], mn[1], mn[2]);
  tree.getMetricMax(mx[0], mx[1], mx[2]);
  return extentOf(mn, mx, tree.size(), o, path);
}

pm::field::GridGeometry3D bandGeometry(const Extent& e, double res) {
  pm::field::GridGeometry3D g;
  g.resolution = res;
  g.origin_x = std::floor(e.mnx / res + 1e-9) * res;
  g.origin_y = std::floor(e.mny / res + 1e-9) * res;
  g.origin_z = std::floor(e.z_lo / res + 1e-9) * res;
  g.width = std::max(1, static_cast<int>(std::ceil((e.mxx - g.origin_x) / res - 1e-9)));
  g.height = std::max(1, static_cast<int>(std::ceil((e.mxy - g.origin_y) / res - 1e-9)));
  g.depth = std::max(1, static_cast<int>(std::ceil((e.z_hi - g.origin_z) / res - 1e-9)));
  return g;
}

void checkOctoMapMemory(const pm::field::GridGeometry3D& g, std::size_t voxels,
                        const BuildParams& p, const std::string& path) {
  const double need = estimatedOctoMapBuildBytes(g.cells(), g.planar().cells(), voxels);
  if (need > p.max_memory_mb * 1024.0 * 1024.0) {
    throw MemoryLimitError(path + ": the 3D field of " + std::to_string(g.width) + " x " +
                           std::to_string(g.height) + " x " + std::to_string(g.depth) +
                           " cells at " + num(g.resolution) + " m would need " + mb(need) +
                           " MB to build, above --max-memory-mb " + num(p.max_memory_mb) +
                           " (use a coarser --resolution or a narrower band)");
  }
}

// Occupied voxels of the band (centre in [z_lo, z_hi]), rasterised onto the grid; an
// empty band is an InputError that says where the occupied voxels are.
// `each_leaf(visit)` calls visit(x, y, z, size, occupied) for every leaf of the map.
template <class EachLeaf>
pm::field::OccupiedVoxels3D bandVoxels(const EachLeaf& each_leaf,
                                       const pm::field::GridGeometry3D& g, const Extent& e,
                                       const std::string& path) {
  pm::field::OccupiedVoxels3D occ;
  occ.geometry = g;
  const double res = g.resolution;
  double occ_z_lo = 1e300, occ_z_hi = -1e300;
  each_leaf([&](double lx, double ly, double lz, double size, bool occupied) {
    if (!occupied) return;
    const double half = 0.5 * size;
    occ_z_lo = std::min(occ_z_lo, lz - half);
    occ_z_hi = std::max(occ_z_hi, lz + half);
    if (lz + half <= e.z_lo || lz - half > e.z_hi) return;
    int x0, x1, y0, y1, z0, z1;
    if (!cellRange(lx, half, g.origin_x, res, g.width, &x0, &x1) ||
        !cellRange(ly, half, g.origin_y, res, g.height, &y0, &y1) ||
        !cellRange(lz, half, g.origin_z, res, g.depth, &z0, &z1)) {
      return;
    }
    for (int z = z0; z <= z1; ++z) {
      const double cz = g.cellCenterZ(z);
      if (cz < e.z_lo || cz > e.z_hi) continue;
      for (int y = y0; y <= y1; ++y)
        for (int x = x0; x <= x1; ++x) occ.add(x, y, z);
    }
  });
  if (occ.size() == 0) {
    const std::string span = occ_z_lo <= occ_z_hi
                                 ? "the occupied voxels span z " + fixed2(occ_z_lo) + " .. " +
                                       fixed2(occ_z_hi) + " m"
                                 : "the map has no occupied voxel at all";
    throw InputError(path, "",
                     "no occupied voxel in the band z " + num(e.z_lo) + " .. " + num(e.z_hi) +
                         " m (" + span + "), nothing to match against");
  }
  return occ;
}

// The box of the map the planar grid reads: the map's x/y extent, the robot's body slice
// in z, as the float corners the library's bounding-box iterator takes.
std::pair<octomap::point3d, octomap::point3d> planeBox(const Extent& e, const OctoMapParams& o) {
  return {octomap::point3d(static_cast<float>(e.mnx), static_cast<float>(e.mny),
                           static_cast<float>(o.robot_z_min_m)),
          octomap::point3d(static_cast<float>(e.mxx), static_cast<float>(e.mxy),
                           static_cast<float>(o.robot_z_max_m))};
}

// The planar free-space grid at the robot's height (METHOD §4 seeds on it): free where
// the body slice is known free, occupied where a voxel of it is occupied.
// `each_box_leaf(visit)` calls visit(x, y, z, size, occupied) for every leaf planeBox's
// bounding-box iteration yields.
template <class EachLeaf>
pm::field::OccupancyGrid2D robotPlane(const EachLeaf& each_box_leaf,
                                      const pm::field::GridGeometry3D& g,
                                      const OctoMapParams& o) {
  const pm::field::GridGeometry2D g2 = g.planar();
  pm::field::OccupancyGrid2D plane(g2, pm::field::kUnknown);
  for (int pass = 0; pass < 2; ++pass) {  // free first, then occupied over it
    each_box_leaf([&](double lx, double ly, double lz, double size, bool occupied) {
      if (occupied != (pass == 1)) return;
      const double half = 0.5 * size;
      if (lz + half <= o.robot_z_min_m || lz - half >= o.robot_z_max_m) return;
      int x0, x1, y0, y1;
      if (!cellRange(lx, half, g.origin_x, g.resolution, g.width, &x0, &x1) ||
          !cellRange(ly, half, g.origin_y, g.resolution, g.height, &y0, &y1)) {
        return;
      }
      for (int y = y0; y <= y1; ++y)
        for (int x = x0; x <= x1; ++x)
          plane.state[g2.index(x, y)] = occupied ? pm::field::kOccupied : pm::field::kFree;
    });
  }
  return plane;
}

// Free cells closer than the robot's radius to an occupied one become unknown.
void keepRobotClear(pm::field::OccupancyGrid2D& plane, double radius_m) {
  if (!(radius_m > 0)) return;
  const pm::field::GridGeometry2D& g2 = plane.geometry;
  std::vector<std::uint8_t> sites(plane.state.size());
  for (std::size_t i = 0; i < sites.size(); ++i) sites[i] = plane.state[i] == pm::field::kOccupied;
  const std::vector<double> sq = pm::field::squaredDistanceTransform2D(sites, g2.width, g2.height);
  const double r_cells = radius_m / g2.resolution;
  for (std::size_t i = 0; i < sq.size(); ++i) {
    if (plane.state[i] == pm::field::kFree && sq[i] < r_cells * r_cells) {
      plane.state[i] = pm::field::kUnknown;
    }
  }
}

}  // namespace

double estimatedOctoMapBuildBytes(std::size_t cells3d, std::size_t cells2d,
                                  std::size_t occupied_voxels) {
  // field 4 B/voxel; planar occupancy 1 B + clearance EDT 8 B + sites 1 B per column;
  // 4 B per listed occupied voxel.
  return 4.0 * cells3d + 10.0 * cells2d + 4.0 * occupied_voxels;
}

namespace {

// What the 3D field and its planar grid are made of, from either reader.
struct BandInputs {
  Extent extent{};
  pm::field::GridGeometry3D geometry;
  pm::field::OccupiedVoxels3D occupied;
  pm::field::OccupancyGrid2D plane;
  double tree_resolution = 0.0;
};

// The OctoMap library's tree: the stream's test oracle.
BandInputs readWithLibrary(const std::string& path, const BuildParams& p) {
  std::unique_ptr<octomap::OcTree> tree = readTree(path);
  BandInputs in;
  in.extent = extentOf(*tree, p.octomap, path);
  in.tree_resolution = tree->getResolution();
  in.geometry = bandGeometry(in.extent, p.resolution_m > 0 ? p.resolution_m : in.tree_resolution);
  // Before the voxel list, which a fine resampling makes long.
  checkOctoMapMemory(in.geometry, 0, p, path);
  const octomap::OcTree& t = *tree;
  auto each = [&t](auto it, auto end, auto&& visit) {
    for (; it != end; ++it) {
      visit(it.getX(), it.getY(), it.getZ(), it.getSize(), t.isNodeOccupied(*it));
    }
  };
  in.occupied = bandVoxels(
      [&](auto&& visit) { each(t.begin_leafs(), t.end_leafs(), visit); }, in.geometry,
      in.extent, path);
  checkOctoMapMemory(in.geometry, in.occupied.size(), p, path);
  const std::pair<octomap::point3d, octomap::point3d> box = planeBox(in.extent, p.octomap);
  in.plane = robotPlane(
      [&](auto&& visit) {
        each(t.begin_leafs_bbx(box.first, box.second), t.end_leafs_bbx(), visit);
      },
      in.geometry, p.octomap);
  return in;
}

// The file read as a stream of leaves (octree_stream.hpp): no tree in memory; three passes
// over the bytes (extent, band, planar grid), each yielding the leaves the library's
// iterators would.
BandInputs readStreamed(const std::string& path, const BuildParams& p) {
  const OctreeStream stream(path);
  BandInputs in;
  Bounds b;
  stream.forEachLeaf([&b](const OctreeLeaf& l) { b.add(l); });
  in.extent = extentOf(b.mn, b.mx, stream.nodes(), p.octomap, path);
  in.tree_resolution = stream.resolution();
  in.geometry = bandGeometry(in.extent, p.resolution_m > 0 ? p.resolution_m : in.tree_resolution);
  checkOctoMapMemory(in.geometry, 0, p, path);
  in.occupied = bandVoxels(
      [&](auto&& visit) {
        stream.forEachLeaf(
            [&](const OctreeLeaf& l) { visit(l.x, l.y, l.z, l.size, l.occupied); });
      },
      in.geometry, in.extent, path);
  checkOctoMapMemory(in.geometry, in.occupied.size(), p, path);
  // leaf_bbx_iterator(min, max): keys of the float corners (no leaf at all if one is
  // outside the tree), then a node is kept where [key - off, key + off] meets them, off
  // being the library's centre offset at the node's depth (0 for a single voxel).
  const std::pair<octomap::point3d, octomap::point3d> box = planeBox(in.extent, p.octomap);
  std::uint16_t kmin[3], kmax[3];
  bool box_valid = true;
  for (int a = 0; a < 3; ++a) {
    box_valid = box_valid && stream.coordToKey(box.first(a), &kmin[a]) &&
                stream.coordToKey(box.second(a), &kmax[a]);
  }
  in.plane = robotPlane(
      [&](auto&& visit) {
        if (!box_valid) return;
        stream.forEachLeaf([&](const OctreeLeaf& l) {
          const int off = 32768 >> l.depth;
          for (int a = 0; a < 3; ++a) {
            if (!(kmin[a] <= l.key[a] + off && kmax[a] >= l.key[a] - off)) return;
          }
          visit(l.x, l.y, l.z, l.size, l.occupied);
        });
      },
      in.geometry, p.octomap);
  return in;
}

}  // namespace

pm::mapfile::MapData buildOctoMap(const std::string& path, const BuildParams& p,
                                  OctoMapReader reader) {
  const OctoMapParams& o = p.octomap;
  checkOctoMapParams(p);
  BandInputs in =
      reader == OctoMapReader::Stream ? readStreamed(path, p) : readWithLibrary(path, p);
  const Extent& e = in.extent;
  const pm::field::GridGeometry3D& g = in.geometry;
  keepRobotClear(in.plane, o.robot_radius_m);

  pm::mapfile::MapData map;
  const std::size_t n_occ = in.occupied.size();
  map.field3d = pm::field::GridField3D::build(in.occupied, pm::field::FieldParams{p.d_max_m});
  in.occupied = {};
  map.occupancy = std::move(in.plane);
  map.meta.z_min_m = e.z_lo;
  map.meta.origin_z_m = g.origin_z;
  const std::string name = std::filesystem::path(path).filename().string();
  map.meta.source = "OctoMap " + name + ": " + std::to_string(n_occ) +
                    " occupied cells in the band z " + num(e.z_lo) + " .. " + num(e.z_hi) + " m";
  map.meta.parameters = {{"input", name},
                         {"resolution_m", num(g.resolution)},
                         {"d_max_m", num(p.d_max_m)},
                         {"builder", "pm-map-build"},
                         {"octomap_resolution_m", num(in.tree_resolution)},
                         {"z_min_m", num(e.z_lo)},
                         {"z_max_m", num(e.z_hi)},
                         {"robot_z_min_m", num(o.robot_z_min_m)},
                         {"robot_z_max_m", num(o.robot_z_max_m)},
                         {"robot_radius_m", num(o.robot_radius_m)}};
  return map;
}

}  // namespace pm::mapbuild
