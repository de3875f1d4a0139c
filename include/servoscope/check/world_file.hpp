// A world file (docs/corridor.md): the corridor's walls, the robot and its
// sensors, the goal. TOML, read as strictly as a spec: an unknown key, a
// missing wall or a sensor cone of 90° or more is a file:line:col error.
#pragma once
#define SERVOSCOPE_HEADER_STAGE SERVOSCOPE_STAGE_CHECK
#include "servoscope/base/stage.hpp"
#include <string>

#include "servoscope/world/world.hpp"

namespace servoscope {

World load_world(const std::string& path);
World parse_world(const std::string& text, const std::string& path);

}  // namespace servoscope
