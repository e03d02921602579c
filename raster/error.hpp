// The one exception type raster throws: invalid state or input detected at a
// bind or draw call. Raster never lets bad input reach undefined behaviour;
// it refuses at the call that received it, with a message saying what and where.
#pragma once

#include <stdexcept>
#include <string>

namespace raster {

class InvalidArgument : public std::invalid_argument {
 public:
  explicit InvalidArgument(const std::string& what) : std::invalid_argument(what) {}
};

}  // namespace raster
