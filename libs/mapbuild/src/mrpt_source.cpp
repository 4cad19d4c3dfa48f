#include "mrpt_source.hpp"

#include <filesystem>
#include <mrpt/io/CFileGZInputStream.h>
#include <mrpt/maps/COccupancyGridMap2D.h>
#include <mrpt/maps/CSimpleMap.h>
#include <mrpt/obs/CObservation2DRangeScan.h>
#include <mrpt/obs/CSensoryFrame.h>
#include <mrpt/poses/CPose3D.h>
#include <mrpt/poses/CPose3DPDF.h>
#include <mrpt/serialization/CArchive.h>

#include "pm/io/error.hpp"
#include "pm/mrpt_io/mrpt_convert.hpp"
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

// One serialized MRPT object from a plain or gzip file; a file MRPT cannot parse is an
// InputError with MRPT's innermost message.
template <typename T>
void readMrptFile(const std::string& path, const std::string& class_name, T& object) {
  pm::io::requireFile(path);
  try {
    mrpt::io::CFileGZInputStream f;
    if (!f.open(path)) throw pm::io::InputError(path, "", "cannot open the file");
    auto arch = mrpt::serialization::archiveFrom(f);
    arch >> object;
  } catch (const pm::io::InputError&) {
    throw;
  } catch (const std::exception& e) {
    throw pm::io::InputError(path, "",
                             "not a readable MRPT " + class_name + " (corrupt or truncated): " +
                                 pm::mrpt_io::describeMrptError(e.what()));
  }
}

}  // namespace

pm::field::OccupancyGrid2D loadMrptGridMap(const std::string& path,
                                           const ProbabilityThresholds& t) {
  mrpt::maps::COccupancyGridMap2D grid;
  readMrptFile(path, "COccupancyGridMap2D", grid);
  return convert(grid, t, path);
}

std::vector<RangeScan> loadMrptSimpleMapScans(const std::string& path, std::size_t* keyframes) {
  mrpt::maps::CSimpleMap sm;
  readMrptFile(path, "CSimpleMap", sm);
  if (sm.empty()) throw pm::io::InputError(path, "", "the simplemap holds no keyframe");
  if (keyframes) *keyframes = sm.size();
  std::vector<RangeScan> scans;
  for (const auto& kf : sm) {
    if (!kf.pose || !kf.sf) continue;
    const mrpt::poses::CPose3D robot = kf.pose->getMeanVal();
    for (const auto& o : *kf.sf) {
      const auto obs = std::dynamic_pointer_cast<mrpt::obs::CObservation2DRangeScan>(o);
      if (!obs) continue;
      // The beam geometry as pm::mrpt_io reads it (CObservation2DRangeScan::getScanAngle),
      // placed at the keyframe's pose through the scan's sensorPose (seen from above).
      const pm::sensors::LaserScan scan = pm::mrpt_io::toLaserScan(*obs);
      const mrpt::poses::CPose3D laser = robot + obs->sensorPose;
      RangeScan rs;
      rs.laser_pose = {laser.x(), laser.y(), laser.yaw()};
      rs.angle_start_rad = scan.angle_start_rad;
      rs.angle_step_rad = scan.angle_step_rad;
      rs.range_max_m = scan.range_max_m;
      rs.ranges = scan.ranges;
      // An invalid beam is MRPT's "no return": at the sensor's max range, as CARMEN
      // writes it, so both inputs clear the same free space.
      for (std::size_t i = 0; i < rs.ranges.size(); ++i) {
        if (!scan.valid[i]) rs.ranges[i] = static_cast<float>(scan.range_max_m);
      }
      scans.push_back(std::move(rs));
    }
  }
  if (scans.empty()) {
    throw pm::io::InputError(path, "", "the simplemap holds no 2D laser scan to map");
  }
  return scans;
}

}  // namespace pm::mapbuild
