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

std::string replaceOnce(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  if (at == std::string::npos || text.find(from, at + 1) != std::string::npos)
    throw std::invalid_argument("replaceOnce: '" + from + "' does not occur exactly once");
  return text.replace(at, from.size(), to);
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
