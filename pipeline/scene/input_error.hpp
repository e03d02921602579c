// Bad input: a scene, mesh, image or argument penumbra refuses. The message
// is one line naming where (file, JSON path such as `lights[0].radius`, line)
// and what is wrong; the programs print it on stderr and exit with code 2.
#pragma once

#include <stdexcept>
#include <string>

namespace pipeline {

class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace pipeline
