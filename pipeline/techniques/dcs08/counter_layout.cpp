#include "pipeline/techniques/dcs08/counter_layout.hpp"

#include "pipeline/scene/input_error.hpp"

namespace pipeline {

int targetsFor(int samples, const shaders::FloatCounters& counters) {
  const int channels = (samples + counters.per_channel - 1) / counters.per_channel;
  return (channels + 3) / 4;
}

CounterLayout chooseCounterLayout(int samples, int max_targets, int base, int max_hard_count,
                                  int step) {
  const std::string fit = std::to_string(samples) + " counters in " + std::to_string(max_targets) +
                          " RGBA32F target" + (max_targets == 1 ? "" : "s");
  if (base != 0) {
    const shaders::FloatCounters c = shaders::FloatCounters::ofBase(base);
    if (c.per_channel == 0)
      throw InputError("dcs08: base " + std::to_string(base) + " is not 256, 64, 16 or 8");
    const int targets = targetsFor(samples, c);
    if (targets > max_targets)
      throw InputError("dcs08: base " + std::to_string(base) + " holds " +
                       std::to_string(4 * c.per_channel) + " counters a target, so " + fit +
                       " do not fit (" + std::to_string(targets) + " targets needed)");
    return {c, targets, "base " + std::to_string(base) + " forced by the parameter"};
  }
  const int need = max_hard_count + step;
  const std::string held = "the largest hard count " + std::to_string(max_hard_count) + " + " +
                           std::to_string(step) +
                           (step == 1 ? "" : " (a caster's units of opacity past one edge)");
  CounterLayout largest_fitting;
  bool any = false;
  for (const int b : {8, 16, 64, 256}) {
    const shaders::FloatCounters c = shaders::FloatCounters::ofBase(b);
    const int targets = targetsFor(samples, c);
    if (targets > max_targets) continue;
    largest_fitting = {c, targets, ""};
    any = true;
    if (c.maxCounter() >= need) {
      return {c, targets,
              "auto: base " + std::to_string(b) + ", the smallest whose counters (at most " +
                  std::to_string(c.maxCounter()) + ") hold " + held};
    }
  }
  if (!any) throw InputError("dcs08: no base fits " + fit + " (base 8 holds 32 counters a target)");
  largest_fitting.reason = "auto: no base that fits " + fit + " holds " + held + "; base " +
                           std::to_string(largest_fitting.counters.base()) +
                           ", the largest that fits: counters may carry";
  return largest_fitting;
}

}  // namespace pipeline
