#include <iostream>

#include "pm/buildinfo/buildinfo.hpp"
#include "pm/msl/lut_tool.hpp"

int main(int argc, char** argv) {
  if (pm::buildinfo::isVersionRequest(argc, argv)) {
    std::cout << pm::buildinfo::versionText("pm-lut");
    return 0;
  }
  return pm::msl::runLutTool(argc, argv, std::cout, std::cerr);
}
