// The cross-field checks of a loaded model (gear layouts, the stage chain, the direction of
// rotation, the drive and the drum), run by the loader after every value passed the schema
// (model/schema.h). Internal to src/model.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "model/model.h"

namespace shearer {

/// "FILE:LINE: <element> attribute: warning: message" in the format of ModelError::what().
std::string formatWarning(const SourceRef& where, const std::string& attribute,
                          const std::string& message);

/// Gives the line of an attribute of the element at `where` (the element's line if unknown).
using AttributeLocator = std::function<int(const SourceRef& where, const std::string& attribute)>;

/// Cross-field checks of a model whose single values are already in range: planetary layout
/// (tooth numbers, assembly, adjacency, contact ratios, duplicate angles), mesh stiffness
/// order, the chain of explicit stages and shafts, the direction of the drum, drum geometry.
/// Throws ModelError; appends warnings (unusual but legal values) to *warnings if given.
void checkModel(const Model& model, const AttributeLocator& locate,
                std::vector<std::string>* warnings);

}  // namespace shearer
