// libFuzzer target of the model loader: any byte string is either a model or a ModelError.
// Anything else (another exception, a crash, a sanitizer report, a hang) is a finding. A model
// that loads must also survive the resolved writer: written out and read back it is the same
// model field for field, and loads without a ModelError.
//
// Byte-level mutations rarely turn a valid model into one with a single extreme value, which
// is where the loader's arithmetic lives, so half of the mutations are done here: an
// attribute value (the text between quotes) is replaced by an edge value (zero, negative,
// huge, tiny, non-finite, empty, an odd unit).
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "model/model_io.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  shearer::Model model;
  try {
    std::vector<std::string> warnings;
    model = shearer::loadModelFromString(text, "fuzz.urdf", &warnings);
  } catch (const shearer::ModelError&) {
    return 0;  // the contract: a clean rejection
  }
  const std::string written = shearer::writeModel(model);
  try {
    const shearer::Model back = shearer::loadModelFromString(written, "written.urdf");
    if (!shearer::sameModel(model, back)) {
      std::fprintf(stderr, "write-then-read changed the model:\n%s\n", written.c_str());
      std::abort();
    }
  } catch (const shearer::ModelError& e) {
    std::fprintf(stderr, "the resolved model of a valid file is rejected: %s\n", e.what());
    std::abort();
  }
  return 0;
}

namespace {

const char* const kEdgeValues[] = {
    "0",
    "-1",
    "1",
    "2",
    "3",
    "1000000000",
    "-1000000000",
    "2147483647",
    "999999999",
    "1e308",
    "-1e308",
    "1e-308",
    "4.9e-324",
    "1e999",
    "nan",
    "inf",
    "-inf",
    "",
    " ",
    "1e300 m",
    "1e-300 m",
    "0 mm",
    "-0",
    "+5",
    "0x10",
    "1,5",
    "1 2",
    "0 90 180 270 deg",
    "0 0 deg",
    "1e9 deg",
    "360 deg",
    "89.9999 deg",
    "90 deg",
    "1e-9",
    "0.999999999",
    "65536",
    "1e20 N/m",
    "1e-20 N/m",
    "1e6 kN*m",
    "1 MPa",
    "1e-12 s",
    "1e12 us",
    "housing",
    "motor",
    "sun",
    "planet",
    "carrier",
    "ring",
    "drum",
    "shaft1",
    "shaft2",
    "rear",
    "dol",
    "ideal",
    "quasi_static",
    "true",
    "delta",
    "external",
    "sun_planet",
    "ring_planet",
    "geometry",
    "root_crack",
    "spall",
    "missing",
    "linear",
    "picks",
    "power",
    "evans",
    "30 %",
    "100 %",
    "0 %",
    "-5 %",
    "1e9 %",
};

}  // namespace

extern "C" std::size_t LLVMFuzzerMutate(std::uint8_t* data, std::size_t size, std::size_t max_size);

extern "C" std::size_t LLVMFuzzerCustomMutator(std::uint8_t* data, std::size_t size,
                                               std::size_t max_size, unsigned int seed) {
  std::minstd_rand rng(seed);
  if (rng() % 2 == 0) return LLVMFuzzerMutate(data, size, max_size);
  // The quoted spans: value i is text[begin[i], end[i]).
  std::vector<std::size_t> begin, end;
  for (std::size_t i = 0; i + 1 < size; ++i) {
    if (data[i] == '=' && data[i + 1] == '"') {
      const void* close = std::memchr(data + i + 2, '"', size - i - 2);
      if (!close) break;
      begin.push_back(i + 2);
      end.push_back(static_cast<const std::uint8_t*>(close) - data);
      i = end.back();
    }
  }
  if (begin.empty()) return LLVMFuzzerMutate(data, size, max_size);
  const std::size_t k = rng() % begin.size();
  const char* value = kEdgeValues[rng() % (sizeof(kEdgeValues) / sizeof(kEdgeValues[0]))];
  const std::size_t len = std::strlen(value);
  const std::size_t new_size = size - (end[k] - begin[k]) + len;
  if (new_size > max_size) return LLVMFuzzerMutate(data, size, max_size);
  std::memmove(data + begin[k] + len, data + end[k], size - end[k]);
  std::memcpy(data + begin[k], value, len);
  return new_size;
}
