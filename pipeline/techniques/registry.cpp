// The registry: every technique that exists, in a fixed order (the order of
// `penumbra list`, the demo and the bench). A new technique is one line here
// plus its own folder.
#include "pipeline/frame/technique.hpp"
#include "pipeline/techniques/accum/accum.hpp"
#include "pipeline/techniques/dcs08/dcs08.hpp"
#include "pipeline/techniques/flood04/flood04.hpp"
#include "pipeline/techniques/hard_sm/hard_sm.hpp"
#include "pipeline/techniques/hard_sv/hard_sv.hpp"
#include "pipeline/techniques/none/none.hpp"
#include "pipeline/techniques/ssoc07/ssoc07.hpp"
#include "pipeline/techniques/ssv03/ssv03.hpp"
#include "pipeline/techniques/wedge02/wedge02.hpp"

namespace pipeline {

const std::vector<std::unique_ptr<Technique>>& techniques() {
  static const std::vector<std::unique_ptr<Technique>> all = [] {
    std::vector<std::unique_ptr<Technique>> v;
    v.push_back(std::make_unique<NoShadows>());
    v.push_back(std::make_unique<HardShadowVolumes>());
    v.push_back(std::make_unique<ShadowMaps>(false));
    v.push_back(std::make_unique<ShadowMaps>(true));
    v.push_back(std::make_unique<Accumulation>());
    v.push_back(std::make_unique<PenumbraWedges2002>());
    v.push_back(std::make_unique<SoftShadowVolumes2003>());
    v.push_back(std::make_unique<FloodFill2004>());
    v.push_back(std::make_unique<SoftShadowOcclusionCamera2007>());
    v.push_back(std::make_unique<DepthComplexitySampling2008>());
    return v;
  }();
  return all;
}

const Technique* findTechnique(const std::string& id) {
  for (const auto& t : techniques())
    if (t->info().id == id) return t.get();
  return nullptr;
}

}  // namespace pipeline
