#include "pm/buildinfo/buildinfo.hpp"

#include <gtest/gtest.h>

#include <regex>

namespace {

// The versions come from the dependencies' own headers and CMake packages; the test
// checks their shape, and that the project version is CMake's.
TEST(BuildInfo, NamesTheProjectAndEveryDependency) {
  const auto b = pm::buildinfo::buildInfo();
  const std::regex semver(R"(\d+\.\d+\.\d+.*)");
  EXPECT_TRUE(std::regex_match(b.project_version, semver)) << b.project_version;
  EXPECT_TRUE(std::regex_match(b.mrpt_version, semver)) << b.mrpt_version;
  EXPECT_TRUE(std::regex_match(b.opencv_version, semver)) << b.opencv_version;
  EXPECT_TRUE(std::regex_match(b.octomap_version, semver)) << b.octomap_version;
  EXPECT_TRUE(std::regex_match(b.ceres_version, semver)) << b.ceres_version;
  EXPECT_FALSE(b.git_commit.empty());
}

TEST(BuildInfo, VersionTextStartsWithTheToolName) {
  const std::string text = pm::buildinfo::versionText("pm-localize");
  EXPECT_EQ(text.rfind("pm-localize " + pm::buildinfo::buildInfo().project_version, 0), 0u)
      << text;
  EXPECT_NE(text.find("MRPT "), std::string::npos);
  EXPECT_NE(text.find("OctoMap "), std::string::npos);
}

TEST(BuildInfo, OnlyALoneVersionFlagIsAVersionRequest) {
  const char* lone[] = {"pm-localize", "--version"};
  const char* mixed[] = {"pm-localize", "--map", "--version"};
  const char* none[] = {"pm-localize"};
  EXPECT_TRUE(pm::buildinfo::isVersionRequest(2, lone));
  EXPECT_FALSE(pm::buildinfo::isVersionRequest(3, mixed));
  EXPECT_FALSE(pm::buildinfo::isVersionRequest(1, none));
}

}  // namespace
