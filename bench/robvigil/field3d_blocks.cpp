// Not a benchmark: how much a sparse-block layout of a 3D field would store (issue 26,
// docs/performance.md "RobVigil: the 3D field"). For blocks of S x S cells in x/y over the
// whole band (S x S x depth) and of S x S x S cells, each overlapping the next by one cell
// as the 2D field's kBlocks4 blocks do (so a trilinear lookup's eight voxels are in one
// block), it counts the blocks that are the constant far field (D = d_max, zero
// gradient), which one shared block could stand for, the distinct block contents,
// which sharing identical blocks would store, and (for blocks over the whole band) the
// blocks whose columns are all the same z profile (far from every wall, under a ceiling:
// zero x/y gradient), which one column of records could stand for; cells past the grid's
// edge count as the constant.
//   field3d_blocks MAP.pmmap
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <exception>
#include <string>
#include <unordered_set>

#include "pm/mapfile/pmmap.hpp"

namespace {

struct Count {
  std::size_t blocks = 0, constant = 0, distinct = 0, uniform_columns = 0, cells_per_block = 0;
};

Count countBlocks(const pm::field::GridField3D& f, int side, int side_z) {
  const pm::field::GridGeometry3D& g = f.geometry();
  const int st = side - 1, st_z = side_z == g.depth ? g.depth : side_z - 1;
  const int bx = (g.width - 1) / st + 1, by = (g.height - 1) / st + 1;
  const int bz = side_z == g.depth ? 1 : (g.depth - 1) / st_z + 1;
  Count c;
  c.cells_per_block = static_cast<std::size_t>(side) * side * side_z;
  std::unordered_set<std::string> seen;
  std::string key;
  for (int k = 0; k < bz; ++k)
    for (int j = 0; j < by; ++j)
      for (int i = 0; i < bx; ++i) {
        key.clear();
        bool constant = true, uniform = true;
        for (int z = k * st_z; z < k * st_z + side_z; ++z) {
          std::uint32_t first = 0;
          for (int y = j * st; y < j * st + side; ++y)
            for (int x = i * st; x < i * st + side; ++x) {
              pm::field::FieldCell3D v{65535, 0, 0};
              if (x < g.width && y < g.height && z < g.depth) v = f.cell(x, y, z);
              constant = constant && v.d == 65535 && v.gx == 0 && v.gy == 0;
              std::uint32_t word;
              std::memcpy(&word, &v, sizeof word);
              if (x == i * st && y == j * st) first = word;
              uniform = uniform && word == first;
              key.append(reinterpret_cast<const char*>(&v), sizeof v);
            }
        }
        ++c.blocks;
        c.constant += constant;
        c.uniform_columns += uniform;
        seen.insert(key);
      }
  c.distinct = seen.size();
  return c;
}

void report(const char* shape, const Count& c, double dense_mb, int depth) {
  const double block_mb = 4.0 * double(c.cells_per_block) / (1 << 20);
  std::printf("%-14s %7zu blocks, constant %5.1f %%, distinct %5.1f %%: "
              "constant shared %7.1f MB, identical shared %7.1f MB (dense %.1f MB)\n",
              shape, c.blocks, 100.0 * double(c.constant) / double(c.blocks),
              100.0 * double(c.distinct) / double(c.blocks),
              double(c.blocks - c.constant + 1) * block_mb, double(c.distinct) * block_mb,
              dense_mb);
  if (depth > 0) {
    const double column_mb = 4.0 * depth / (1 << 20);
    std::printf("%-14s %7s uniform columns %5.1f %%: one column each %7.1f MB\n", "", "",
                100.0 * double(c.uniform_columns) / double(c.blocks),
                double(c.blocks - c.uniform_columns) * block_mb +
                    double(c.uniform_columns) * column_mb);
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: field3d_blocks MAP.pmmap\n");
    return 2;
  }
  try {
    const pm::mapfile::MapData map = pm::mapfile::readPmMap(argv[1]);
    if (!map.is3D()) {
      std::fprintf(stderr, "%s: not a 3D field\n", argv[1]);
      return 1;
    }
    const pm::field::GridField3D& f = map.field3d;
    const pm::field::GridGeometry3D& g = f.geometry();
    const double dense_mb = 4.0 * double(g.cells()) / (1 << 20);
    std::printf("%s: %d x %d x %d voxels\n", argv[1], g.width, g.height, g.depth);
    for (int side : {8, 16, 32}) {
      report((std::to_string(side) + "^2 x depth").c_str(), countBlocks(f, side, g.depth),
             dense_mb, g.depth);
    }
    for (int side : {4, 8, 16}) {
      if (side > g.depth) continue;
      report((std::to_string(side) + "^3").c_str(), countBlocks(f, side, side), dense_mb, 0);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  }
  return 0;
}
