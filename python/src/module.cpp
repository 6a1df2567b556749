// The compiled part of the Python package shearer (python/shearer/__init__.py re-exports it).
#include "bindings.h"
#include "runtime/simbody_check.h"

PYBIND11_MODULE(_shearer, m) {
  // A Simbody library built otherwise than the one the module was compiled for would crash
  // the interpreter at the first run: refuse the import instead (runtime/simbody_check.h).
  if (const shearer::SimbodyLibraryCheck c = shearer::checkSimbodyLibrary(); !c.matches())
    throw pybind11::import_error("shearer: " + c.message());
  m.doc() = "shearer-sim: the cutting drive of a long-wall shearer (compiled part)";
  m.attr("__version__") = SHEARER_VERSION;
  shearer::python::bindModel(m);
  shearer::python::bindRuns(m);
  shearer::python::bindAnalyses(m);
}
