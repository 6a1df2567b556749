// Models for tests: the shipped files, loaded once, and small variations of them.
#pragma once

#include <string>

#include "model/model.h"

namespace shearer::test {

/// models/shearer.urdf, loaded (throws on any loader error).
const Model& shearerModel();
/// models/test_rig.urdf, loaded.
const Model& testRigModel();
/// Full path of a shipped model file.
std::string modelPath(const std::string& file);
/// Whole text of a file (throws when it cannot be read).
std::string readFileText(const std::string& path);

}  // namespace shearer::test
