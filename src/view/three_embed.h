// three.js (the npm package `three`, pinned in tools/view/package-lock.json) as compiled
// into the program: tools/view/view.cmake reads build/three.module.min.js and
// examples/jsm/controls/OrbitControls.js from tools/view/node_modules at build time into
// a generated .cpp. When three was not installed (tools/setup.sh not run) both are empty
// and `view` / `--html` refuse with a message saying so.
#pragma once

#include <string_view>

namespace gg::view {

std::string_view three_module_source();   // three.module.min.js, or empty
std::string_view orbit_controls_source();  // OrbitControls.js, or empty
std::string_view three_version();          // package version, or empty

}  // namespace gg::view
