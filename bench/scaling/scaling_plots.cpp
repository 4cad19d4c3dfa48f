// The three pictures of docs/performance.md "Scaling" from a CSV of measured figures
// (bench/scaling/figures.csv holds the table's):
//   scaling_plots FIGURES.csv OUT_DIR
// FIGURES.csv: a header line, then one line per case:
//   layout,area_km2,field_MB,file_MB,build_s,load_s,resident_MB
// Writes OUT_DIR/scaling-size.png (field and file size against area, per layout),
// OUT_DIR/scaling-time.png (build and load time against area) and
// OUT_DIR/scaling-memory.png (resident memory while tracking against area).
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "pm/plot/chart.hpp"

namespace {

struct Row {
  double area, field, file, build, load, resident;
};

bool writeFile(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary);
  out << bytes;
  out.close();
  if (!out) std::fprintf(stderr, "scaling_plots: cannot write %s\n", path.c_str());
  return static_cast<bool>(out);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: scaling_plots FIGURES.csv OUT_DIR\n");
    return 2;
  }
  std::ifstream in(argv[1]);
  if (!in) {
    std::fprintf(stderr, "scaling_plots: cannot read %s\n", argv[1]);
    return 1;
  }
  std::string line;
  std::getline(in, line);  // header
  std::map<std::string, std::vector<Row>> by_layout;
  int n = 1;
  while (std::getline(in, line)) {
    ++n;
    if (line.empty()) continue;
    std::istringstream s(line);
    std::string layout;
    Row r{};
    char c = 0;
    if (!std::getline(s, layout, ',') ||
        !(s >> r.area >> c >> r.field >> c >> r.file >> c >> r.build >> c >> r.load >> c >>
          r.resident)) {
      std::fprintf(stderr,
                   "%s:%d: expected layout,area_km2,field_MB,file_MB,build_s,load_s,resident_MB\n",
                   argv[1], n);
      return 1;
    }
    by_layout[layout].push_back(r);
  }
  pm::plot::LineChart size{"2D field size against map area (0.05 m cells)", "map area [km^2]",
                           "size [MB]", {}, {}};
  pm::plot::LineChart time{"2D field build and load time against map area", "map area [km^2]",
                           "time [s]", {}, {}};
  pm::plot::LineChart memory{"Resident memory while tracking against map area",
                             "map area [km^2]", "resident [MB]", {}, {}};
  const pm::plot::Color colors[] = {pm::plot::kBlue, pm::plot::kOrange, pm::plot::kGreen,
                                    pm::plot::kRed};
  int k = 0;
  for (const auto& [layout, rows] : by_layout) {
    pm::plot::Series field{layout + " field in memory", {}, {}, colors[k % 4], 2, true};
    pm::plot::Series file{layout + " .pmmap file", {}, {}, colors[(k + 2) % 4], 1, true};
    pm::plot::Series build{layout + " build", {}, {}, colors[k % 4], 2, true};
    pm::plot::Series load{layout + " load", {}, {}, colors[(k + 2) % 4], 1, true};
    pm::plot::Series resident{layout + " resident", {}, {}, colors[k % 4], 2, true};
    for (const Row& r : rows) {
      field.x.push_back(r.area), field.y.push_back(r.field);
      file.x.push_back(r.area), file.y.push_back(r.file);
      build.x.push_back(r.area), build.y.push_back(r.build);
      load.x.push_back(r.area), load.y.push_back(r.load);
      resident.x.push_back(r.area), resident.y.push_back(r.resident);
    }
    size.series.push_back(field);
    size.series.push_back(file);
    time.series.push_back(build);
    time.series.push_back(load);
    memory.series.push_back(resident);
    ++k;
  }
  if (by_layout.empty()) {
    std::fprintf(stderr, "%s: no figures after the header\n", argv[1]);
    return 1;
  }
  size.x_from_zero = time.x_from_zero = memory.x_from_zero = true;
  const std::string dir = argv[2];
  const bool ok = writeFile(dir + "/scaling-size.png", pm::plot::renderLineChart(size).png()) &&
                  writeFile(dir + "/scaling-time.png", pm::plot::renderLineChart(time).png()) &&
                  writeFile(dir + "/scaling-memory.png", pm::plot::renderLineChart(memory).png());
  return ok ? 0 : 1;
}
