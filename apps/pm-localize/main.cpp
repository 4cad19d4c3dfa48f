#include <iostream>

#include "pm/buildinfo/buildinfo.hpp"
#include "pm/localize_tool/tool.hpp"

int main(int argc, char** argv) {
  if (pm::buildinfo::isVersionRequest(argc, argv)) {
    std::cout << pm::buildinfo::versionText("pm-localize");
    return 0;
  }
  return pm::localize_tool::runLocalizeTool(argc, argv);
}
