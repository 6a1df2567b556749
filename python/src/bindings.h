// The parts of the Python module _shearer (pybind11), one function per group of bindings.
#pragma once

#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <vector>

#include "model/model.h"

// The model's lists of bodies and stages are bound as lists of references, so that
// model.stages[0].z_1 = 21 changes the model (docs in python/README.md).
PYBIND11_MAKE_OPAQUE(std::vector<shearer::BodyParams>)
PYBIND11_MAKE_OPAQUE(std::vector<shearer::SpurStageParams>)
PYBIND11_MAKE_OPAQUE(std::vector<shearer::ToothFaultParams>)

namespace shearer::python {

/// The model structs, load_model, load_model_string, Model.write, Model.validate and the
/// exception ModelError.
void bindModel(pybind11::module_& m);
/// The runs (steady_cut, scheme1, scheme2, closed_loop, coordinated), the flags of each and
/// the supervisor's types.
void bindRuns(pybind11::module_& m);
/// Modal analysis, the STFT and its ridges.
void bindAnalyses(pybind11::module_& m);

}  // namespace shearer::python
