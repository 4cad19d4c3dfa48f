#include "mrpt_source.hpp"

#include <filesystem>
#include <mrpt/io/CFileGZInputStream.h>
#include <mrpt/maps/COccupancyGridMap2D.h>
#include <mrpt/maps/CSimpleMap.h>
#include <mrpt/serialization/CArchive.h>

#include "pm/io/error.hpp"
#include "pm/mrpt_io/mrpt_error.hpp"

namespace pm::mapbuild {
namespace {

pm::field::OccupancyGrid2D convert(const mrpt::maps::COccupancyGridMap2D& m,
                                   const ProbabilityThresholds& t, const std::string& path) {
  pm::field::GridGeometry2D g;
  g.width = static_cast<int>(m.getSizeX());
  g.height = static_cast<int>(m.getSizeY());
  g.resolution = m.getResolution();
  g.origin_x = m.getXMin();
  g.origin_y = m.getYMin();
  if (g.width <= 0 || g.height <= 0 || !(g.resolution > 0)) {
    throw pm::io::InputError(path, "", "the MRPT grid is empty or has a bad resolution");
  }
  pm::field::OccupancyGrid2D out(g, pm::field::kUnknown);
  for (int iy = 0; iy < g.height; ++iy) {
    for (int ix = 0; ix < g.width; ++ix) {
      const double occ = 1.0 - m.getCell(ix, iy);  // MRPT stores the probability of free
      if (occ > t.occupied) {
        out.state[g.index(ix, iy)] = pm::field::kOccupied;
      } else if (occ < t.free) {
        out.state[g.index(ix, iy)] = pm::field::kFree;
      }
    }
  }
  return out;
}

}  // namespace

pm::field::OccupancyGrid2D loadMrptGridMap(const std::string& path,
                                           const ProbabilityThresholds& t) {
  pm::io::requireFile(path);
  mrpt::maps::COccupancyGridMap2D grid;
  try {
    mrpt::io::CFileGZInputStream f;
    if (!f.open(path)) throw pm::io::InputError(path, "", "cannot open the file");
    auto arch = mrpt::serialization::archiveFrom(f);
    arch >> grid;
  } catch (const pm::io::InputError&) {
    throw;
  } catch (const std::exception& e) {
    throw pm::io::InputError(path, "",
                             "not a readable MRPT COccupancyGridMap2D (corrupt or truncated): " +
                                 pm::mrpt_io::describeMrptError(e.what()));
  }
  return convert(grid, t, path);
}

pm::field::OccupancyGrid2D loadMrptSimpleMap(const std::string& path, double resolution,
                                             const ProbabilityThresholds& t,
                                             std::size_t* keyframes) {
  pm::io::requireFile(path);
  mrpt::maps::CSimpleMap sm;
  try {
    mrpt::io::CFileGZInputStream f;
    if (!f.open(path)) throw pm::io::InputError(path, "", "cannot open the file");
    auto arch = mrpt::serialization::archiveFrom(f);
    arch >> sm;
  } catch (const pm::io::InputError&) {
    throw;
  } catch (const std::exception& e) {
    throw pm::io::InputError(path, "",
                             "not a readable MRPT CSimpleMap (corrupt or truncated): " +
                                 pm::mrpt_io::describeMrptError(e.what()));
  }
  if (sm.empty()) throw pm::io::InputError(path, "", "the simplemap holds no keyframe");
  if (keyframes) *keyframes = sm.size();
  const float r = static_cast<float>(resolution);
  mrpt::maps::COccupancyGridMap2D grid(-r, r, -r, r, r);  // grows as scans are inserted
  try {
    grid.loadFromSimpleMap(sm);
  } catch (const std::exception& e) {
    throw pm::io::InputError(path, "", "MRPT could not build a grid from the keyframes: " +
                                           pm::mrpt_io::describeMrptError(e.what()));
  }
  return convert(grid, t, path);
}

}  // namespace pm::mapbuild
