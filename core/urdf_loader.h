// URDF reading for RobotDescription, as ROS users know it: the XML is checked first (nesting
// depth, line numbers, xacro left unexpanded, geometry urdfdom would silently drop), mesh URIs
// (package://, file://, relative paths) are resolved, then urdfdom builds the model.
#pragma once

#include <string>
#include <vector>

#include "core/robot_description.h"

namespace ebba {

// Deepest XML element nesting accepted. URDF needs 5 levels (robot/link/visual/geometry/box);
// the limit keeps the recursive XML parser's stack bounded for any input.
constexpr int kMaxUrdfDepth = 64;

// Throws InputError (file and line) when XML elements of `xml` nest deeper than max_depth: the
// XML parsers recurse once per level, so a hostile file would overflow the stack. A linear scan
// that skips comments, CDATA, declarations and quoted attribute values.
void checkXmlDepth(const std::string& xml, const std::string& file, int max_depth,
                   const std::string& needed);

// Fills r.links and r.joints (parents before children, the root first) and r.urdf_file from a
// URDF file. package:// URIs resolve through package_path (see resolveMeshUri). Throws
// InputError naming the file, the line and the link or joint.
void loadUrdfInto(const std::string& file, const std::vector<std::string>& package_path,
                  RobotDescription& r);

// The absolute path of a mesh URI of the URDF `urdf_file`:
//  - package://NAME/REST: REST inside package NAME, found as DIR/NAME or DIR itself (if its
//    package.xml or folder name says NAME) for DIR in package_path, also one and two levels
//    below DIR (a workspace's src/), and as an ancestor folder of the URDF named NAME (a URDF
//    inside its own description package);
//  - file:///ABS: ABS; file://REL and plain REL: relative to the URDF's folder.
// Throws std::runtime_error saying what was searched when the file does not exist.
std::string resolveMeshUri(const std::string& uri, const std::string& urdf_file,
                           const std::vector<std::string>& package_path);

}  // namespace ebba
