// Writes a synthetic OctoMap (.bt) of a square building for the memory and speed figures
// of docs/performance.md: SIZE x SIZE m, 3 m tall (floor slab below 0, ceiling slab
// 2.9-3.0 m), 0.1 m walls on a 10 m grid of rooms with 1 m doors, the air inside known
// free, outside unknown; at RES m (default 0.05). The tree is written straight in
// OctoMap's binary format, recursing over the key space and emitting a uniform box as
// one node, so a 100 x 100 m building needs no 10^8-voxel tree in memory.
//   make_building OUT.bt [SIZE_M] [RES_M]
#include <array>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

namespace {

struct Box {
  double x0, y0, z0, x1, y1, z1;
  bool contains(const Box& b) const {
    return b.x0 >= x0 && b.x1 <= x1 && b.y0 >= y0 && b.y1 <= y1 && b.z0 >= z0 && b.z1 <= z1;
  }
  bool overlaps(const Box& b) const {
    return b.x0 < x1 && b.x1 > x0 && b.y0 < y1 && b.y1 > y0 && b.z0 < z1 && b.z1 > z0;
  }
};

// OctoMap's 2-bit child codes in .bt files: 01 free, 10 occupied, 11 has children.
enum Kind : unsigned { kUnknown = 0, kFree = 1, kOccupied = 2, kMixed = 3 };

struct Building {
  Box outer;                // everything that is known (walls, slabs and air)
  std::vector<Box> solids;  // walls, floor and ceiling slabs
};

Building makeBuilding(double size) {
  Building b;
  b.outer = {0, 0, -0.1, size, size, 3.0};
  b.solids.push_back({0, 0, -0.1, size, size, 0.0});  // floor
  b.solids.push_back({0, 0, 2.9, size, size, 3.0});   // ceiling
  const double t = 0.1;
  for (double w = 0; w <= size + 1e-9; w += 10.0) {
    const double a = std::min(w, size - t);
    for (double s = 0; s < size - 1e-9; s += 10.0) {
      // Two pieces per 10 m segment with a 1 m door in the middle (outer walls closed).
      const bool outer_wall = w < 1e-9 || w > size - 1e-9;
      const double door0 = s + 4.5, door1 = s + 5.5;
      std::vector<std::array<double, 2>> pieces =
          outer_wall ? std::vector<std::array<double, 2>>{{s, s + 10.0}}
                     : std::vector<std::array<double, 2>>{{s, door0}, {door1, s + 10.0}};
      for (const auto& p : pieces) {
        b.solids.push_back({a, p[0], 0.0, a + t, p[1], 2.9});  // wall along y at x = a
        b.solids.push_back({p[0], a, 0.0, p[1], a + t, 2.9});  // wall along x at y = a
      }
    }
  }
  return b;
}

class Writer {
 public:
  Writer(const Building& b, double res) : b_(b), res_(res) {}

  // The tree below the root, as OctoMap's writeBinaryNode would write it.
  std::string tree() {
    std::vector<const Box*> all;
    for (const Box& s : b_.solids) all.push_back(&s);
    node(0, 0, 0, 0, all);
    return out_;
  }
  std::size_t nodes() const { return nodes_; }

 private:
  // Box of the node at `depth` whose key starts at (kx, ky, kz) (keys 0..65535, 32768 at 0).
  Box boxOf(unsigned depth, unsigned kx, unsigned ky, unsigned kz) const {
    const double size = res_ * double(1u << (16 - depth));
    const double x = (double(kx) - 32768.0) * res_, y = (double(ky) - 32768.0) * res_,
                 z = (double(kz) - 32768.0) * res_;
    return {x, y, z, x + size, y + size, z + size};
  }
  Kind classify(const Box& box, unsigned depth, const std::vector<const Box*>& solids) const {
    if (!b_.outer.overlaps(box)) return kUnknown;
    if (depth == 16) {  // a voxel: by its centre
      const double cx = 0.5 * (box.x0 + box.x1), cy = 0.5 * (box.y0 + box.y1), cz = 0.5 * (box.z0 + box.z1);
      const Box c{cx, cy, cz, cx, cy, cz};
      for (const Box* s : solids)
        if (cx >= s->x0 && cx < s->x1 && cy >= s->y0 && cy < s->y1 && cz >= s->z0 && cz < s->z1) return kOccupied;
      return b_.outer.contains(c) ? kFree : kUnknown;
    }
    bool any = false;
    for (const Box* s : solids) {
      if (s->contains(box)) return kOccupied;
      any = any || s->overlaps(box);
    }
    if (!any && b_.outer.contains(box)) return kFree;
    return kMixed;
  }
  void node(unsigned depth, unsigned kx, unsigned ky, unsigned kz, const std::vector<const Box*>& solids) {
    const unsigned half = 1u << (15 - depth);
    unsigned char bytes[2] = {0, 0};
    std::array<std::vector<const Box*>, 8> sub;
    std::array<bool, 8> inner{};
    std::array<std::array<unsigned, 3>, 8> keys{};
    for (unsigned i = 0; i < 8; ++i) {
      keys[i] = {kx + ((i & 1) ? half : 0), ky + ((i & 2) ? half : 0), kz + ((i & 4) ? half : 0)};
      const Box box = boxOf(depth + 1, keys[i][0], keys[i][1], keys[i][2]);
      for (const Box* s : solids)
        if (s->overlaps(box)) sub[i].push_back(s);
      const Kind k = classify(box, depth + 1, sub[i]);
      if (k != kUnknown) ++nodes_;
      inner[i] = k == kMixed;
      bytes[i / 4] |= static_cast<unsigned char>(k << (2 * (i % 4)));
    }
    out_.push_back(char(bytes[0]));
    out_.push_back(char(bytes[1]));
    for (unsigned i = 0; i < 8; ++i)
      if (inner[i]) node(depth + 1, keys[i][0], keys[i][1], keys[i][2], sub[i]);
  }

  Building b_;  // a copy: the writer outlives the expression that made the building
  double res_;
  std::string out_;
  std::size_t nodes_ = 1;  // the root
};

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: make_building OUT.bt [SIZE_M=100] [RES_M=0.05]\n");
    return 2;
  }
  const double size = argc > 2 ? std::atof(argv[2]) : 100.0;
  const double res = argc > 3 ? std::atof(argv[3]) : 0.05;
  if (!(size >= 10 && size <= 1000) || !(res > 0.001 && res <= 1)) {
    std::fprintf(stderr, "make_building: SIZE_M in 10..1000, RES_M in (0.001, 1]\n");
    return 2;
  }
  Writer w(makeBuilding(size), res);
  const std::string tree = w.tree();
  std::ofstream out(argv[1], std::ios::binary);
  out << "# Octomap OcTree binary file\n# synthetic building (bench/robvigil/make_building)\n"
      << "id OcTree\nsize " << w.nodes() << "\nres " << res << "\ndata\n";
  out.write(tree.data(), static_cast<std::streamsize>(tree.size()));
  if (!out) return 1;
  std::printf("wrote %s: %.0f x %.0f x 3 m at %g m, %zu nodes, %zu bytes\n", argv[1], size, size,
              res, w.nodes(), tree.size());
  return 0;
}
