#pragma once
// The synthetic maps of docs/performance.md "Scaling", shared by bench_scaling and
// campus_bench: a square building of rooms, a campus of buildings, a logistics hall.
#include <algorithm>
#include <cmath>

#include "pm/sim/world.hpp"

namespace pm::bench {

// A square building side_m wide: rooms of room_m x room_m, each inner wall with a 1 m door
// in the middle of every room side, so that any size has an office-like wall density and a
// scan anywhere sees several walls in several directions.
inline pm::sim::World buildingWorld(double side_m, double room_m = 5.0) {
  pm::sim::World w;
  w.addBox(0.0, 0.0, side_m, side_m);
  const int rooms = std::max(1, static_cast<int>(std::round(side_m / room_m)));
  const double step = side_m / rooms;
  const double door = 1.0;
  for (int i = 1; i < rooms; ++i) {
    const double c = i * step;
    for (int j = 0; j < rooms; ++j) {
      const double a = j * step, b = (j + 1) * step, m = 0.5 * (a + b);
      // Wall x = c from y = a to b, and wall y = c from x = a to b, each with a door.
      w.walls.push_back({{c, a}, {c, m - door / 2}});
      w.walls.push_back({{c, m + door / 2}, {c, b}});
      w.walls.push_back({{a, c}, {m - door / 2, c}});
      w.walls.push_back({{m + door / 2, c}, {b, c}});
    }
  }
  // A pillar in every room, off-centre, so that no two rooms look alike in every direction
  // only by symmetry of the scan's origin.
  for (int i = 0; i < rooms; ++i) {
    for (int j = 0; j < rooms; ++j) {
      const double x = i * step + 0.3 * step, y = j * step + 0.65 * step;
      w.addBox(x, y, x + 0.4, y + 0.4, true);
    }
  }
  return w;
}

// A building of w x h m at (x0, y0): 5 m rooms, a 1 m door in the middle of each inner
// wall, two doors in the outer wall, a pillar in every room.
inline void addBuilding(pm::sim::World& world, double x0, double y0, double w, double h) {
  const double room = 5.0, door = 1.0;
  const int nx = static_cast<int>(std::round(w / room)), ny = static_cast<int>(std::round(h / room));
  auto wallX = [&](double x, double ya, double yb, bool with_door) {  // wall along y at x
    const double m = 0.5 * (ya + yb);
    if (!with_door) return world.walls.push_back({{x, ya}, {x, yb}});
    world.walls.push_back({{x, ya}, {x, m - door / 2}});
    world.walls.push_back({{x, m + door / 2}, {x, yb}});
  };
  auto wallY = [&](double y, double xa, double xb, bool with_door) {
    const double m = 0.5 * (xa + xb);
    if (!with_door) return world.walls.push_back({{xa, y}, {xb, y}});
    world.walls.push_back({{xa, y}, {m - door / 2, y}});
    world.walls.push_back({{m + door / 2, y}, {xb, y}});
  };
  for (int i = 0; i <= nx; ++i) {
    for (int j = 0; j < ny; ++j) {
      const bool outer = i == 0 || i == nx;
      wallX(x0 + i * room, y0 + j * room, y0 + (j + 1) * room, !outer || j == ny / 2);
    }
  }
  for (int j = 0; j <= ny; ++j) {
    for (int i = 0; i < nx; ++i) {
      const bool outer = j == 0 || j == ny;
      wallY(y0 + j * room, x0 + i * room, x0 + (i + 1) * room, !outer || i == nx / 2);
    }
  }
  for (int i = 0; i < nx; ++i) {
    for (int j = 0; j < ny; ++j) {
      const double x = x0 + i * room + 1.5, y = y0 + j * room + 3.2;
      world.addBox(x, y, x + 0.4, y + 0.4, true);
    }
  }
}

// Buildings of 60 x 40 m on a 100 m pitch (a quarter of the site built), a fence round it.
inline pm::sim::World campus(double side) {
  pm::sim::World w;
  w.addBox(0.0, 0.0, side, side);
  for (double x = 20.0; x + 60.0 < side; x += 100.0) {
    for (double y = 30.0; y + 40.0 < side; y += 100.0) addBuilding(w, x, y, 60.0, 40.0);
  }
  return w;
}

// 500 x 350 m (10,000 x 7,000 cells at 0.05 m): racks of 40 x 1.2 m in rows 4 m apart.
inline pm::sim::World hall() {
  pm::sim::World w;
  w.addBox(0.0, 0.0, 499.9, 349.9);
  for (double x = 10.0; x + 40.0 < 490.0; x += 50.0) {
    for (double y = 10.0; y + 1.2 < 340.0; y += 5.2) w.addBox(x, y, x + 40.0, y + 1.2, true);
  }
  return w;
}

}  // namespace pm::bench
