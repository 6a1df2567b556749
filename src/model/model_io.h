// Model files: loading (URDF + shearer: extension elements), validation and writing.
// The tag reference is models/README.md. No urdfdom or XML-parser types appear here.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

#include "model/model.h"

namespace shearer {

/// Thrown for any invalid model. what() is
/// "FILE:LINE: <element> attribute: problem, expected ..." (attribute omitted when the
/// problem concerns the element as a whole, LINE omitted when unknown).
struct ModelError : std::runtime_error {
  SourceRef where;        ///< file, 1-based line and element of the offending value
  std::string attribute;  ///< attribute name, "" for the element as a whole
  std::string problem;    ///< what is wrong
  std::string expected;   ///< what would be right
  ModelError(SourceRef where, std::string attribute, std::string problem, std::string expected);
};

/// Loads and validates a model file (all values converted to SI). Warnings (legal but
/// unusual values) are appended to *warnings if given, one line each, "FILE:LINE: ...".
/// Throws ModelError for anything invalid.
Model loadModel(const std::string& path, std::vector<std::string>* warnings = nullptr);

/// Same, from a string; `name` stands for the file name in messages and in source_file.
Model loadModelFromString(const std::string& xml, const std::string& name,
                          std::vector<std::string>* warnings = nullptr);

/// Writes the model back out as a complete, resolved model file: URDF links and joints plus
/// every extension element, every default filled in, every value in SI with its unit written
/// out. loadModelFromString(writeModel(m), ...) equals m field for field (see sameModel).
std::string writeModel(const Model& model);

/// Field-by-field equality: doubles compared exactly; SourceRef and source_file ignored.
bool sameModel(const Model& a, const Model& b);

/// Validates a model built in code with the same rules as a file (it is written out and read
/// back); throws ModelError, with line numbers of the written text, named "<model>".
void validateModel(const Model& model, std::vector<std::string>* warnings = nullptr);

}  // namespace shearer
