// The contract test every force law shares: a law whose parameter is spoiled must throw from
// validate() with a message that names the owner, the parameter and the value it got.
#pragma once

#include <catch2/catch.hpp>
#include <functional>
#include <string>
#include <vector>

namespace shearer::test {

/// One bad parameter: the name its message must contain and how to spoil a good law with it.
template <class Law>
struct SpoiledParameter {
  std::string name;                 ///< e.g. "stiffness k"
  std::function<void(Law&)> spoil;  ///< sets the bad value on a copy of the good law
};

/// Each spoiled copy of `good` throws "<owner>: ... <name> ... got <value>" from validate().
template <class Law>
void checkRejections(const Law& good, const std::string& owner,
                     const std::vector<SpoiledParameter<Law>>& bad) {
  CHECK_NOTHROW(good.validate());
  for (const auto& b : bad) {
    INFO(b.name);
    Law law = good;
    b.spoil(law);
    CHECK_THROWS_WITH(law.validate(), Catch::Contains(owner + ": ") && Catch::Contains(b.name) &&
                                          Catch::Contains("got "));
  }
}

}  // namespace shearer::test
