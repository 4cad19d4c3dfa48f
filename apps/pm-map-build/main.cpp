#include <iostream>

#include "pm/buildinfo/buildinfo.hpp"
#include "pm/mapbuild/tool.hpp"

int main(int argc, char** argv) {
  if (pm::buildinfo::isVersionRequest(argc, argv)) {
    std::cout << pm::buildinfo::versionText("pm-map-build");
    return 0;
  }
  return pm::mapbuild::runMapBuildTool(argc, argv);
}
