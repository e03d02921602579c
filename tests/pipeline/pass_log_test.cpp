// The pass log's scope guard and the parameter declarations: a PassScope
// records its pass on end() and on a plain scope exit, drops it when an
// exception leaves the scope (so the log takes the next pass), and a
// parameter whose default breaks its own range is refused when declared.
#include <gtest/gtest.h>

#include <stdexcept>

#include "pipeline/frame/pass_log.hpp"
#include "pipeline/frame/technique.hpp"

namespace {

TEST(PassLog, ScopeEndsAndDropsPasses) {
  pipeline::PassLog log;
  {
    pipeline::PassScope scope(log, "ended");
    log.count("work", 3);
    scope.end();
  }
  { pipeline::PassScope scope(log, "left"); }
  try {
    pipeline::PassScope scope(log, "failed");
    log.count("work", 1);
    throw std::runtime_error("a pass failed half way");
  } catch (const std::runtime_error&) {
  }
  pipeline::PassScope next(log, "next");  // begin() would throw if "failed" were open
  next.end();
  ASSERT_EQ(log.passes().size(), 3u);
  EXPECT_EQ(log.passes()[0].name, "ended");
  ASSERT_EQ(log.passes()[0].technique_counters.size(), 1u);
  EXPECT_EQ(log.passes()[0].technique_counters[0].second, 3u);
  EXPECT_EQ(log.passes()[1].name, "left");
  EXPECT_EQ(log.passes()[2].name, "next");
  EXPECT_TRUE(log.passes()[2].technique_counters.empty());  // nothing of "failed" kept
}

TEST(TechniqueParams, DeclarationsCarryTheirTypeRangeAndDefault) {
  const pipeline::ParamSpec k = pipeline::param::integer("k", 1, 32767, 255, "LI units");
  EXPECT_EQ(k.type, pipeline::ParamSpec::Type::Int);
  EXPECT_EQ(k.describe(), "k (int in [1, 32767], default 255): LI units");
  const pipeline::ParamSpec f =
      pipeline::param::choice("falloff", {"linear", "smooth"}, "smooth", "the falloff");
  EXPECT_EQ(f.describe(), "falloff (one of linear smooth, default \"smooth\"): the falloff");
  EXPECT_EQ(pipeline::param::flag("culling", true, "x").describe(),
            "culling (true or false, default true): x");
  EXPECT_EQ(pipeline::param::number("near", 1e-6, 1e6, 0.02, "x").default_value.get<double>(),
            0.02);
}

TEST(TechniqueParams, ADefaultOutsideItsOwnRangeIsRefused) {
  EXPECT_THROW(pipeline::param::integer("k", 1, 10, 11, ""), std::logic_error);
  EXPECT_THROW(pipeline::param::integer("k", 1, 10, 0, ""), std::logic_error);
  EXPECT_THROW(pipeline::param::number("x", 0.0, 1.0, 1.5, ""), std::logic_error);
  EXPECT_THROW(pipeline::param::choice("c", {"a", "b"}, "z", ""), std::logic_error);
  EXPECT_NO_THROW(pipeline::param::integer("k", 1, 10, 10, ""));  // the ends are in range
  EXPECT_NO_THROW(pipeline::param::number("x", 0.0, 1.0, 0.0, ""));
}

}  // namespace
