#include "mrpt_source.hpp"

#include <mrpt/io/CFileGZInputStream.h>
#include <mrpt/maps/COccupancyGridMap2D.h>
#include <mrpt/maps/CSimpleMap.h>
#include <mrpt/obs/CObservation2DRangeScan.h>
#include <mrpt/obs/CSensoryFrame.h>
#include <mrpt/poses/CPose3DPDF.h>
#include <mrpt/serialization/CArchive.h>
#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>

#include "pm/common/numeric.hpp"

#include "pm/io/error.hpp"

namespace pm::mapbuild {
namespace {

void requireFile(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw pm::io::InputError(path, "", "no such file");
  }
}

// MRPT's exception texts nest one "Message:" per level and end in a stack trace; the
// innermost message is the cause (e.g. "(EOF?) Cannot read requested number of bytes").
std::string firstLine(const std::string& s) {
  std::size_t at = s.rfind("Message:");
  at = at == std::string::npos ? 0 : at + 8;
  const std::size_t begin = s.find_first_not_of(' ', at);
  if (begin == std::string::npos) return s;
  const std::size_t end = s.find('\n', begin);
  return s.substr(begin, end == std::string::npos ? std::string::npos : end - begin);
}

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

template <typename T>
T readLE(const unsigned char* p) {
  T v;
  std::memcpy(&v, p, sizeof(T));  // MRPT archives are little endian; so is every target here
  return v;
}

}  // namespace

bool peekMrptGridGeometry(const std::string& path, pm::field::GridGeometry2D* out,
                          double* bytes_per_cell) {
  // CArchive object header: (0x80 | name length), the class name, a version byte; then
  // COccupancyGridMap2D's fields: [bits per cell (version >= 3)], size_x, size_y
  // (uint32), x_min, x_max, y_min, y_max, resolution (float).
  static const std::string kName = "COccupancyGridMap2D";
  unsigned char buf[64] = {};
  gzFile f = gzopen(path.c_str(), "rb");
  if (!f) return false;
  const int n = gzread(f, buf, sizeof buf);
  gzclose(f);
  const std::size_t head = 1 + kName.size() + 1;
  if (n < static_cast<int>(head + 1 + 8 + 20)) return false;
  if (buf[0] != (0x80 | kName.size()) || std::memcmp(buf + 1, kName.data(), kName.size()) != 0) {
    return false;
  }
  const unsigned version = buf[head - 1];
  for (const bool with_bits : {version >= 3, version < 3}) {
    const unsigned char* p = buf + head + (with_bits ? 1 : 0);
    const unsigned bits = with_bits ? buf[head] : 8;
    const auto sx = readLE<std::uint32_t>(p), sy = readLE<std::uint32_t>(p + 4);
    const float x0 = readLE<float>(p + 8), x1 = readLE<float>(p + 12);
    const float y0 = readLE<float>(p + 16), y1 = readLE<float>(p + 20);
    const float res = readLE<float>(p + 24);
    const bool sane = (bits == 8 || bits == 16) && std::isfinite(x0) && std::isfinite(x1) &&
                      std::isfinite(y0) && std::isfinite(y1) && res > 0 && std::isfinite(res);
    if (!sane) continue;
    // Self-consistent only: cells x resolution must span the stored extent (2 cells of
    // slack for MRPT's rounding). Otherwise the layout was not what we think.
    if (std::abs(double(sx) * res - (double(x1) - x0)) > 2.0 * res ||
        std::abs(double(sy) * res - (double(y1) - y0)) > 2.0 * res) {
      continue;
    }
    out->width = pm::saturatingCeil<int>(double(sx));
    out->height = pm::saturatingCeil<int>(double(sy));
    out->resolution = res;
    out->origin_x = x0;
    out->origin_y = y0;
    *bytes_per_cell = bits / 8.0;
    return true;
  }
  return false;
}

pm::field::OccupancyGrid2D loadMrptGridMap(const std::string& path,
                                           const ProbabilityThresholds& t,
                                           const GridCheck& check) {
  requireFile(path);
  pm::field::GridGeometry2D peeked;
  double mrpt_bytes = 0.0;
  // A header we cannot read is left to MRPT, which then reports the file as corrupt.
  if (check && peekMrptGridGeometry(path, &peeked, &mrpt_bytes)) check(peeked, mrpt_bytes);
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
                                 firstLine(e.what()));
  }
  return convert(grid, t, path);
}

pm::field::OccupancyGrid2D loadMrptSimpleMap(const std::string& path, double resolution,
                                             const ProbabilityThresholds& t,
                                             std::size_t* keyframes, const GridCheck& check) {
  requireFile(path);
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
                                 firstLine(e.what()));
  }
  if (sm.empty()) throw pm::io::InputError(path, "", "the simplemap holds no keyframe");
  if (keyframes) *keyframes = sm.size();
  if (check) {
    // The grid MRPT will grow to: every keyframe pose, widened by the farthest valid
    // range of its scans (sensor offset included), before any cell is allocated.
    double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0;
    for (std::size_t i = 0; i < sm.size(); ++i) {
      const auto pair = sm.getAsPair(i);
      if (!pair.pose || !pair.sf) continue;
      const mrpt::poses::CPose3D p = pair.pose->getMeanVal();
      double reach = 0.0;
      for (const auto& obs : *pair.sf) {
        const auto* scan = dynamic_cast<const mrpt::obs::CObservation2DRangeScan*>(obs.get());
        if (!scan) continue;
        const double off = std::hypot(scan->sensorPose.x(), scan->sensorPose.y());
        for (std::size_t k = 0; k < scan->getScanSize(); ++k) {
          if (scan->getScanRangeValidity(k)) {
            reach = std::max(reach, off + std::min<double>(scan->getScanRange(k), scan->maxRange));
          }
        }
      }
      x0 = std::min(x0, p.x() - reach);
      x1 = std::max(x1, p.x() + reach);
      y0 = std::min(y0, p.y() - reach);
      y1 = std::max(y1, p.y() + reach);
    }
    if (x1 >= x0 && y1 >= y0) {
      pm::field::GridGeometry2D g;
      g.resolution = resolution;
      g.origin_x = x0;
      g.origin_y = y0;
      g.width = pm::saturatingCeil<int>((x1 - x0) / resolution + 1.0);
      g.height = pm::saturatingCeil<int>((y1 - y0) / resolution + 1.0);
      check(g, 1.0);  // MRPT's cells are one byte (8-bit cellType)
    }
  }
  const float r = static_cast<float>(resolution);
  mrpt::maps::COccupancyGridMap2D grid(-r, r, -r, r, r);  // grows as scans are inserted
  try {
    grid.loadFromSimpleMap(sm);
  } catch (const std::exception& e) {
    throw pm::io::InputError(path, "", "MRPT could not build a grid from the keyframes: " +
                                           firstLine(e.what()));
  }
  return convert(grid, t, path);
}

}  // namespace pm::mapbuild
