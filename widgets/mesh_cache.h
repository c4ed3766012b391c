// MeshCache: mesh files of URDF visuals (dae, stl, obj, ply: whatever osgDB reads) loaded once per
// file and shared by every shape that shows them, scaled and coloured per shape.
#pragma once

#include <map>
#include <osg/MatrixTransform>
#include <osg/Node>
#include <string>

#include "sim/snapshot.h"

namespace ebba::widgets {

class MeshCache {
 public:
  // The node drawing a Mesh shape in its own frame: the file's geometry under a scale transform,
  // with the shape's colour as material unless it keeps the file's own (Shape::mesh_colored).
  // A file osgDB cannot read gives an empty group and an entry in errors().
  osg::ref_ptr<osg::Node> node(const sim::Shape& shape);
  // File -> why it could not be read.
  const std::map<std::string, std::string>& errors() const { return errors_; }

 private:
  std::map<std::string, osg::ref_ptr<osg::Node>> loaded_;
  std::map<std::string, std::string> errors_;
};

}  // namespace ebba::widgets
