#include "widgets/mesh_cache.h"

#include <osg/Group>
#include <osg/Material>
#include <osgDB/Options>
#include <osgDB/ReadFile>

namespace ebba::widgets {

osg::ref_ptr<osg::Node> MeshCache::node(const sim::Shape& shape) {
  const std::string file = shape.mesh_file ? *shape.mesh_file : std::string();
  auto it = loaded_.find(file);
  if (it == loaded_.end()) {
    // ROS tools read OBJ coordinates as they are; OSG's OBJ reader would turn them from y-up
    // to z-up unless told not to.
    osg::ref_ptr<osgDB::Options> options = new osgDB::Options("noRotation");
    osg::ref_ptr<osg::Node> n = file.empty() ? nullptr : osgDB::readRefNodeFile(file, options);
    if (!n) errors_[file] = file.empty() ? "no mesh file" : "osgDB cannot read the file";
    it = loaded_.emplace(file, n).first;
  }
  osg::ref_ptr<osg::MatrixTransform> t = new osg::MatrixTransform;
  t->setMatrix(
      osg::Matrixd::scale(shape.mesh_scale.x(), shape.mesh_scale.y(), shape.mesh_scale.z()));
  if (!it->second) return t;  // nothing to draw; the reason is in errors()
  t->addChild(it->second);
  osg::StateSet* ss = t->getOrCreateStateSet();
  // URDF meshes are often in mm with scale 0.001: lighting needs the normals renormalized.
  ss->setMode(GL_NORMALIZE, osg::StateAttribute::ON);
  if (shape.mesh_colored) {
    osg::ref_ptr<osg::Material> m = new osg::Material;
    const osg::Vec4 c(shape.color.r, shape.color.g, shape.color.b, shape.color.a);
    m->setDiffuse(osg::Material::FRONT_AND_BACK, c);
    m->setAmbient(osg::Material::FRONT_AND_BACK, c * 0.6f);
    ss->setAttributeAndModes(m, osg::StateAttribute::ON | osg::StateAttribute::OVERRIDE);
  }
  return t;
}

}  // namespace ebba::widgets
