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
/// `text` with its one occurrence of `from` replaced by `to` (throws std::invalid_argument when
/// `from` occurs never or more than once: a variation must change exactly what it names).
std::string replaceOnce(std::string text, const std::string& from, const std::string& to);

}  // namespace shearer::test
