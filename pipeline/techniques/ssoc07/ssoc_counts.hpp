// ssoc07's chain outcomes summed over a frame (shaders::SsocCases per pixel),
// and their counters in stats.json: the emulated pass and the twin count
// the same way.
#pragma once

#include <cstdint>

#include "pipeline/frame/pass_log.hpp"
#include "shaders_cpp/ssoc07/ssoc_distortion.hpp"

namespace pipeline {

struct SsocCaseTotals {
  uint64_t penumbra_pixels = 0;  // pixels with a tap inside a region
  uint64_t plain = 0, same = 0, one_relevant = 0, multiplied = 0, hidden = 0, limit = 0;

  void add(const shaders::SsocCases& c) {
    plain += c.plain;
    same += c.same;
    one_relevant += c.one_relevant;
    multiplied += c.multiplied;
    hidden += c.hidden;
    limit += c.limit;
    penumbra_pixels += (c.same + c.one_relevant + c.multiplied + c.hidden + c.limit) > 0;
  }
  void record(PassLog& log) const {
    log.count("penumbra_pixels", penumbra_pixels);
    log.count("taps_plain", plain);
    log.count("chain_same_region", same);
    log.count("chain_one_relevant", one_relevant);
    log.count("chain_multiplied", multiplied);
    log.count("chain_still_hidden", hidden);
    log.count("chain_limit", limit);
  }
};

}  // namespace pipeline
