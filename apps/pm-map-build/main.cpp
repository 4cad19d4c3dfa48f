#include "pm/mapbuild/tool.hpp"

int main(int argc, char** argv) { return pm::mapbuild::runMapBuildTool(argc, argv); }
