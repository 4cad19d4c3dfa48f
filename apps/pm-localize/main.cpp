#include "pm/localize_tool/tool.hpp"

int main(int argc, char** argv) { return pm::localize_tool::runLocalizeTool(argc, argv); }
