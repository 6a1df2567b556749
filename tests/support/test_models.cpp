#include "support/test_models.h"

#include <fstream>
#include <sstream>
#include <stdexcept>

#include "model/model_io.h"

namespace shearer::test {

std::string modelPath(const std::string& file) {
  return std::string(SHEARER_MODELS_DIR) + "/" + file;
}

std::string readFileText(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

const Model& shearerModel() {
  static const Model m = loadModel(modelPath("shearer.urdf"));
  return m;
}

const Model& testRigModel() {
  static const Model m = loadModel(modelPath("test_rig.urdf"));
  return m;
}

}  // namespace shearer::test
