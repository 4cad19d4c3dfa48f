// pm-map-build end to end through runMapBuildTool: good builds, --info, and every bad
// input of issue 3 giving a clear message and a non-zero exit code.
#include <gtest/gtest.h>

#include <tuple>

#include <algorithm>
#include <filesystem>
#include <sstream>

#include "pm/mapbuild/tool.hpp"
#include "pm/mapfile/pmmap.hpp"
#include "test_util.hpp"

namespace pm::mapbuild {
namespace {

using test::listDir;
using test::makeTempDir;
using test::writeFile;
using test::writePgm;

using pm::test::ToolRun;

ToolRun run(std::vector<std::string> args) {
  return pm::test::runTool(runMapBuildTool, "pm-map-build", std::move(args));
}

bool has(const std::string& text, const std::string& what) {
  return text.find(what) != std::string::npos;
}

class MapBuildTool : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = makeTempDir("tool"); }
  std::string path(const std::string& name) const { return dir_ + "/" + name; }

  // 30 x 20 px, white with a black square outline: a valid map.
  std::string writeRoomPgm(const std::string& name) const {
    std::vector<std::uint8_t> grey(30 * 20, 255);
    for (int c = 3; c < 27; ++c) grey[3 * 30 + c] = grey[16 * 30 + c] = 0;
    for (int r = 3; r < 17; ++r) grey[r * 30 + 3] = grey[r * 30 + 26] = 0;
    writePgm(path(name), 30, 20, grey);
    return path(name);
  }
  std::string writeYaml(const std::string& name, const std::string& text) const {
    writeFile(path(name), text);
    return path(name);
  }
  // A failed build must leave neither the output nor a temporary beside it.
  void expectOnlyInputs(const std::vector<std::string>& inputs) const {
    std::vector<std::string> names = listDir(dir_);
    std::sort(names.begin(), names.end());
    std::vector<std::string> want = inputs;
    std::sort(want.begin(), want.end());
    EXPECT_EQ(names, want);
  }

  std::string dir_;
};

TEST_F(MapBuildTool, HelpListsEveryInputType) {
  const ToolRun r = run({"--help"});
  EXPECT_EQ(r.code, 0);
  for (const char* ext : {".simplemap", ".gridmap", ".yaml", ".pgm", ".png", ".log", ".clf",
                          ".bz2", ".gz", ".ini", "--info", "--max-memory-mb", "--preview"}) {
    EXPECT_TRUE(has(r.out, ext)) << ext;
  }
}

TEST_F(MapBuildTool, BuildsAYamlMapAndInfoDescribesIt) {
  writeRoomPgm("room.pgm");
  const std::string yaml = writeYaml(
      "room.yaml",
      "image: room.pgm\nresolution: 0.05\norigin: [-0.75, -0.5, 0.0]\nnegate: 0\n"
      "occupied_thresh: 0.65\nfree_thresh: 0.196\n");
  ToolRun r = run(
      {yaml, "--out", path("room.pmmap"), "--preview", path("room.png"), "--d-max", "1.5"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(has(r.out, "30 x 20 cells")) << r.out;
  const pm::mapfile::MapData m = pm::mapfile::readPmMap(path("room.pmmap"));
  EXPECT_EQ(m.occupancy.count(pm::field::kOccupied), 2u * 24 + 2u * 12);
  EXPECT_FLOAT_EQ(m.field.dMax(), 1.5f);
  EXPECT_TRUE(std::filesystem::file_size(path("room.png")) > 1000);
  r = run({"--info", path("room.pmmap")});
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(has(r.out, "size: 30 x 20 cells")) << r.out;
  EXPECT_TRUE(has(r.out, "origin: -0.750, -0.500 m")) << r.out;
  EXPECT_TRUE(has(r.out, "ROS map_server map room.yaml")) << r.out;
  r = run({yaml, "--out", path("q.pmmap"), "--quiet"});
  EXPECT_EQ(r.code, 0);
  EXPECT_EQ(r.out, "");
  EXPECT_EQ(r.err, "");
}

// --field-layout: auto (the default) keeps a small map's dense cells, blocks4 writes the
// sparse blocks (.pmmap version 3, its occupancy a view of the file), anything else is a
// usage error naming the three values.
TEST_F(MapBuildTool, TheFieldLayoutIsChosenBySizeOrAsAskedFor) {
  writeRoomPgm("room.pgm");
  const std::string yaml = writeYaml(
      "room.yaml",
      "image: room.pgm\nresolution: 0.05\norigin: [0, 0, 0.0]\nnegate: 0\n"
      "occupied_thresh: 0.65\nfree_thresh: 0.196\n");
  ToolRun r = run({yaml, "--out", path("auto.pmmap"), "--quiet"});
  ASSERT_EQ(r.code, 0) << r.err;
  const pm::mapfile::MapData a = pm::mapfile::readPmMap(path("auto.pmmap"));
  EXPECT_EQ(a.field.layout(), pm::field::FieldLayout::kDense16);
  r = run({yaml, "--out", path("blocks.pmmap"), "--field-layout", "blocks4", "--quiet"});
  ASSERT_EQ(r.code, 0) << r.err;
  const pm::mapfile::MapData b = pm::mapfile::readPmMap(path("blocks.pmmap"));
  EXPECT_EQ(b.field.layout(), pm::field::FieldLayout::kBlocks4);
  EXPECT_TRUE(b.occupancy.state.isView());
  EXPECT_EQ(b.occupancy.state, a.occupancy.state);
  r = run({"--info", path("blocks.pmmap")});
  EXPECT_TRUE(has(r.out, "pmmap version 3")) << r.out;
  EXPECT_TRUE(has(r.out, "field_layout: blocks4")) << r.out;
  r = run({yaml, "--out", path("bad.pmmap"), "--field-layout", "sparse"});
  EXPECT_NE(r.code, 0);
  EXPECT_TRUE(has(r.err, "--field-layout must be auto, blocks4 or dense16, got \"sparse\""))
      << r.err;
  EXPECT_FALSE(std::filesystem::exists(path("bad.pmmap")));
}

TEST_F(MapBuildTool, NumbersOutOfRangeNameTheOptionAndTheRange) {
  for (const auto& [opt, v, expected] :
       {std::tuple<std::string, std::string, std::string>{"--resolution", "1e-12",
                                                          "--resolution must be in [0.0001, 100]"},
        {"--d-max", "1e9", "--d-max must be in [0.001, 100]"},
        {"--max-memory-mb", "0", "--max-memory-mb must be in [1, 1e+07]"}}) {
    const ToolRun r = run({"in.yaml", "--out", "x.pmmap", opt, v});
    EXPECT_EQ(r.code, 2) << opt;
    EXPECT_NE(r.err.find(expected), std::string::npos) << r.err;
  }
}

TEST_F(MapBuildTool, MissingFile) {
  const ToolRun r = run({path("nothere.yaml"), "--out", path("m.pmmap")});
  EXPECT_EQ(r.code, 1);
  EXPECT_TRUE(has(r.err, path("nothere.yaml") + ": no such file")) << r.err;
  expectOnlyInputs({});
}

TEST_F(MapBuildTool, UnknownExtension) {
  writeFile(path("map.jpg"), "xx");
  const ToolRun r = run({path("map.jpg"), "--out", path("m.pmmap")});
  EXPECT_EQ(r.code, 1);
  EXPECT_TRUE(has(r.err, "map.jpg: unknown input type")) << r.err;
}

TEST_F(MapBuildTool, CorruptAndTruncatedInputs) {
  writeFile(path("bad.png"), "\x89PNG\r\n\x1a\nnot really a png");
  writeFile(path("bad.gridmap"), std::string(100, '\x07'));
  writeFile(path("bad.simplemap"), "garbage garbage garbage");
  writeFile(path("bad.log"), "ODOM 0 0 0 0 0 0 1.0 host 1.0\nFLASER 180 1.0 2.0\n");
  writeFile(path("bad.log.gz"), std::string("\x1f\x8b\x08\x00", 4) + "cut short");
  for (const char* name : {"bad.png", "bad.gridmap", "bad.simplemap", "bad.log", "bad.log.gz"}) {
    const ToolRun r = run({path(name), "--out", path("m.pmmap"), "--resolution", "0.05"});
    EXPECT_EQ(r.code, 1) << name;
    EXPECT_TRUE(has(r.err, "pm-map-build: error: " + path(name))) << name << ": " << r.err;
  }
  expectOnlyInputs({"bad.png", "bad.gridmap", "bad.simplemap", "bad.log", "bad.log.gz"});
}

TEST_F(MapBuildTool, YamlWithMissingOrWrongFields) {
  writeRoomPgm("room.pgm");
  ToolRun r = run({writeYaml("a.yaml", "image: room.pgm\norigin: [0, 0, 0]\nnegate: 0\n"
                                   "occupied_thresh: 0.65\nfree_thresh: 0.196\n"),
               "--out", path("m.pmmap")});
  EXPECT_EQ(r.code, 1);
  EXPECT_TRUE(has(r.err, "missing key 'resolution'")) << r.err;
  r = run({writeYaml("b.yaml", "image: room.pgm\nresolution: 0.05\norigin: [0, zero, 0]\n"
                               "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n"),
           "--out", path("m.pmmap")});
  EXPECT_EQ(r.code, 1);
  EXPECT_TRUE(has(r.err, "b.yaml:line 3: origin")) << r.err;
  r = run({writeYaml("c.yaml", "image: gone.pgm\nresolution: 0.05\norigin: [0, 0, 0]\n"
                               "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n"),
           "--out", path("m.pmmap")});
  EXPECT_EQ(r.code, 1);
  EXPECT_TRUE(has(r.err, "gone.pgm: no such file")) << r.err;
}

TEST_F(MapBuildTool, ZeroOrNegativeResolution) {
  const std::string img = writeRoomPgm("room.pgm");
  for (const char* res : {"0", "-0.05", "abc"}) {
    const ToolRun r = run({img, "--out", path("m.pmmap"), "--resolution", res});
    EXPECT_EQ(r.code, 2) << res;
    EXPECT_TRUE(has(r.err, "--resolution")) << r.err;
  }
  const ToolRun r = run({img, "--out", path("m.pmmap")});  // a plain image needs one
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(has(r.err, "needs --resolution")) << r.err;
}

TEST_F(MapBuildTool, EmptyMapHasNoOccupiedCell) {
  writePgm(path("white.pgm"), 10, 10, std::vector<std::uint8_t>(100, 255));
  const ToolRun r = run({path("white.pgm"), "--out", path("m.pmmap"), "--resolution", "0.1"});
  EXPECT_EQ(r.code, 1);
  EXPECT_TRUE(has(r.err, "no occupied cell")) << r.err;
  expectOnlyInputs({"white.pgm"});
}

TEST_F(MapBuildTool, FieldOverTheMemoryLimitSaysWhatItNeeds) {
  ToolRun r = run({PM_SOURCE_DIR "/configs/msl-field-official.ini", "--out", path("m.pmmap"),
                     "--resolution", "0.002", "--max-memory-mb", "64"});
  EXPECT_EQ(r.code, 1);
  // 12000 x 8000 cells: above 128 MB of dense cells the automatic layout is the blocks,
  // 10 bytes a cell to build, about 915.5 MB.
  EXPECT_TRUE(has(r.err, "12000 x 8000 cells")) << r.err;
  EXPECT_TRUE(has(r.err, "need about 915.5 MB")) << r.err;
  EXPECT_TRUE(has(r.err, "--max-memory-mb 64")) << r.err;
  // The dense cells asked for: 43 bytes a cell, about 3936.8 MB.
  r = run({PM_SOURCE_DIR "/configs/msl-field-official.ini", "--out", path("m.pmmap"),
           "--resolution", "0.002", "--max-memory-mb", "64", "--field-layout", "dense16"});
  EXPECT_EQ(r.code, 1);
  EXPECT_TRUE(has(r.err, "need about 3936.8 MB")) << r.err;
  expectOnlyInputs({});
}

TEST_F(MapBuildTool, FailedBuildKeepsThePreviousOutput) {
  const std::string img = writeRoomPgm("room.pgm");
  ASSERT_EQ(run({img, "--out", path("m.pmmap"), "--resolution", "0.05"}).code, 0);
  const std::string before = test::readFile(path("m.pmmap"));
  writePgm(path("white.pgm"), 10, 10, std::vector<std::uint8_t>(100, 255));
  EXPECT_EQ(run({path("white.pgm"), "--out", path("m.pmmap"), "--resolution", "0.1"}).code, 1);
  EXPECT_EQ(test::readFile(path("m.pmmap")), before);
  expectOnlyInputs({"room.pgm", "white.pgm", "m.pmmap"});
}

TEST_F(MapBuildTool, CommandLineMistakes) {
  const std::string img = writeRoomPgm("room.pgm");
  EXPECT_EQ(run({img}).code, 2);                                    // no --out
  EXPECT_EQ(run({"--out", path("m.pmmap")}).code, 2);               // no input
  EXPECT_EQ(run({img, "--out", path("m.pmmap"), "--bogus"}).code, 2);
  EXPECT_EQ(run({img, "--out", path("m.pmmap"), "--origin", "1"}).code, 2);
  const ToolRun r = run({PM_SOURCE_DIR "/configs/msl-field-lab.ini", "--out", path("m.pmmap"),
                     "--origin", "1,2"});
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(has(r.err, "--origin applies to plain images only")) << r.err;
}

TEST_F(MapBuildTool, InfoOnACorruptMap) {
  writeFile(path("x.pmmap"), "PMMAP but not really");
  const ToolRun r = run({"--info", path("x.pmmap")});
  EXPECT_EQ(r.code, 1);
  EXPECT_TRUE(has(r.err, path("x.pmmap") + ":byte 0: wrong magic")) << r.err;
}

TEST_F(MapBuildTool, OctoMapWithOnlyAHeaderLineIsTruncated) {
  writeFile(path("m.bt"), "# Octomap OcTree binary file\n");
  const ToolRun r = run({path("m.bt"), "--out", path("m.pmmap")});
  EXPECT_EQ(r.code, 1);
  EXPECT_TRUE(has(r.err, "truncated")) << r.err;
  EXPECT_FALSE(pm::test::fileExists(path("m.pmmap")));
}

// Files that do not hold what the tool needs: an INI without the [field] of an MSL field
// (it would become the official 22 x 14 m field), a directory, an output that is not a
// .pmmap. Each is a one-line error naming the file and a non-zero exit, and no map.
TEST_F(MapBuildTool, InputsWithoutWhatTheToolNeedsAreErrors) {
  writeFile(path("empty.ini"), "");
  ToolRun r = run({path("empty.ini"), "--out", path("m.pmmap")});
  EXPECT_EQ(r.code, 1);
  EXPECT_TRUE(has(r.err, path("empty.ini") + ": no [field] section")) << r.err;
  r = run({PM_SOURCE_DIR "/configs/radish.ini", "--out", path("m.pmmap")});
  EXPECT_EQ(r.code, 1);
  EXPECT_TRUE(has(r.err, "radish.ini: no [field] section")) << r.err;
  std::filesystem::create_directory(path("dir"));
  r = run({"--info", path("dir")});
  EXPECT_EQ(r.code, 1);
  EXPECT_TRUE(has(r.err, path("dir") + ": is a directory (expected a file)")) << r.err;
  r = run({PM_SOURCE_DIR "/configs/msl-field-lab.ini", "--out", path("m.png")});
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(has(r.err, "--out " + path("m.png") + ": the map is written as a .pmmap")) << r.err;
  expectOnlyInputs({"empty.ini", "dir"});
}

// --ros-yaml writes the occupancy grid as a map_server map that reads back as the same
// grid, cell for cell (through the yaml reader, i.e. map_server's thresholds), from a
// build or from a .pmmap; a 3D map gives its free-space grid at the robot's height.
TEST_F(MapBuildTool, RosYamlExportReadsBackAsTheSameGrid) {
  const std::string field = PM_SOURCE_DIR "/configs/msl-field-lab.ini";
  ToolRun r = run({field, "--out", path("f.pmmap"), "--ros-yaml", path("f.yaml"), "--quiet"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(pm::test::fileExists(path("f.pgm")));
  r = run({path("f.yaml"), "--out", path("back.pmmap"), "--quiet"});
  ASSERT_EQ(r.code, 0) << r.err;
  const pm::mapfile::MapData a = pm::mapfile::readPmMap(path("f.pmmap"));
  const pm::mapfile::MapData b = pm::mapfile::readPmMap(path("back.pmmap"));
  EXPECT_EQ(b.occupancy.geometry.width, a.occupancy.geometry.width);
  EXPECT_EQ(b.occupancy.geometry.height, a.occupancy.geometry.height);
  EXPECT_EQ(b.occupancy.geometry.origin_x, a.occupancy.geometry.origin_x);
  EXPECT_EQ(b.occupancy.geometry.origin_y, a.occupancy.geometry.origin_y);
  EXPECT_EQ(b.occupancy.geometry.resolution, a.occupancy.geometry.resolution);
  EXPECT_EQ(b.occupancy.state, a.occupancy.state);
  EXPECT_GT(a.occupancy.count(pm::field::kFree), 0u);
  const std::string bt = PM_SHARED_DATASETS "/octomap/geb079.bt";
  r = run({bt, "--out", path("g.pmmap"), "--quiet"});
  ASSERT_EQ(r.code, 0) << r.err;
  r = run({path("g.pmmap"), "--ros-yaml", path("g.yaml")});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(has(r.out, "the free space at the robot's height")) << r.out;
  r = run({path("g.yaml"), "--out", path("g2.pmmap"), "--quiet"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(pm::mapfile::readPmMap(path("g2.pmmap")).occupancy.state,
            pm::mapfile::readPmMap(path("g.pmmap")).occupancy.state);
  r = run({path("g.pmmap"), "--ros-yaml", path("h.yaml"), "--resolution", "0.1"});
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(has(r.err, "is a pm map already")) << r.err;
}

TEST_F(MapBuildTool, HelpAndVersionAreNamed) {
  const ToolRun r = run({"--help"});
  EXPECT_EQ(r.code, 0);
  EXPECT_TRUE(has(r.out, "--version")) << r.out;
  EXPECT_TRUE(has(r.out, "--ros-yaml")) << r.out;
}

}  // namespace
}  // namespace pm::mapbuild
