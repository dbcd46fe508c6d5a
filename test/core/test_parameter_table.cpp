// The core against the parameter table (cfg/TorsoTracker.cfg, generated as TorsoTrackerParams.h): its struct
// defaults are the table's, and validateParams() checks exactly the table's ranges.
#include <torso_tracker/TorsoTrackerParams.h>
#include <torso_tracker/param_number.hpp>
#include <torso_tracker/pipeline.hpp>

#include "shapes.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <string>
#include <type_traits>

using namespace torso_tracker;

namespace
{
template <typename T>
void setNumber(T* field, double v)
{
  if constexpr (std::is_enum_v<T>)
    *field = static_cast<T>(static_cast<int>(v));
  else
    *field = static_cast<T>(v);
}

bool contains(const std::string& text, const std::string& part)
{
  return text.find(part) != std::string::npos;
}

// validateParams() names `name` as outside its range ("name = v is outside [lo, hi]").
bool outsideItsRange(const std::string& errors, const std::string& name)
{
  std::istringstream parts(errors);
  std::string part;
  while (std::getline(parts, part, ';'))
  {
    const size_t start = part.find_first_not_of(' ');
    if (start != std::string::npos && part.compare(start, name.size() + 3, name + " = ") == 0 &&
        contains(part, " is outside ["))
      return true;
  }
  return false;
}
}  // namespace

TEST(ParameterTable, CompiledCoreDefaultsAreTheTableDefaults)
{
  const PipelineParams p;
  int rows = 0;
#define TT_DEFAULT_ROW(name, type, level, def, lo, hi, field) \
  EXPECT_DOUBLE_EQ(paramNumber(p.field), static_cast<double>(def)) << #name; \
  ++rows;
  TORSO_TRACKER_PARAMS(TT_DEFAULT_ROW)
#undef TT_DEFAULT_ROW
  EXPECT_GE(rows, 40);
  EXPECT_EQ(validateParams(p), "");
}

TEST(ParameterTable, EveryNumberBeyondItsTableRangeIsRejectedByName)
{
#define TT_RANGE_ROW(name, type, level, def, lo, hi, field)                                          \
  if (!std::is_same_v<type, bool>)                                                                   \
  {                                                                                                  \
    for (const double v : {static_cast<double>(lo) - 1.0, static_cast<double>(hi) + 1.0})            \
    {                                                                                                \
      PipelineParams p;                                                                              \
      setNumber(&p.field, v);                                                                        \
      EXPECT_TRUE(outsideItsRange(validateParams(p), #name)) << #name << " = " << v;                 \
    }                                                                                                \
    PipelineParams at_lo, at_hi;                                                                     \
    setNumber(&at_lo.field, static_cast<double>(lo));                                                \
    setNumber(&at_hi.field, static_cast<double>(hi));                                                \
    EXPECT_FALSE(outsideItsRange(validateParams(at_lo), #name)) << #name << " at min";            \
    EXPECT_FALSE(outsideItsRange(validateParams(at_hi), #name)) << #name << " at max";            \
  }
  TORSO_TRACKER_PARAMS(TT_RANGE_ROW)
#undef TT_RANGE_ROW
}

TEST(ParameterTable, NotFiniteValuesAreRejectedWithTheValue)
{
  PipelineParams p;
  p.tracker.run_quantile = std::nan("");
  EXPECT_TRUE(contains(validateParams(p), "run_quantile = nan is outside [0.5, 1]")) << validateParams(p);
  p = PipelineParams();
  p.tracker.torso_half_width = HUGE_VAL;
  EXPECT_TRUE(contains(validateParams(p), "torso_half_width = inf")) << validateParams(p);
  Pipeline pipeline;
  EXPECT_NE(pipeline.setParams(p), "");
  EXPECT_DOUBLE_EQ(pipeline.params().tracker.torso_half_width, PipelineParams().tracker.torso_half_width);
}

TEST(ParameterTable, TorsoTopMustBeAboveTorsoBottom)
{
  PipelineParams p;
  p.tracker.torso_top = 0.6;
  p.tracker.torso_bottom = 0.3;
  std::vector<std::string> involved;
  EXPECT_EQ(crossFieldError(p, &involved), "torso_top = 0.6 must be below torso_bottom = 0.3");
  EXPECT_EQ(involved, (std::vector<std::string>{"torso_top", "torso_bottom"}));
  EXPECT_TRUE(contains(validateParams(p), "torso_top = 0.6 must be below"));
  p.tracker.torso_top = 0.2;
  EXPECT_EQ(crossFieldError(p, nullptr), "");
}

TEST(ParameterTable, NanRunQuantileHandedToTheCoreDirectlyIsNoUndefinedBehaviour)
{
  // The constructor takes what it is given (no validation): the box code must not cast NaN to size_t
  // (UBSan in make test's sanitize hook catches it).
  PipelineParams p;
  p.tracker.run_quantile = std::nan("");
  Pipeline pipeline(p);
  FrameResult r;
  for (int i = 0; i < 4; ++i)
    r = pipeline.process(test::stickFigure(), 0.1 * i);
  ASSERT_TRUE(r.ok);
  EXPECT_TRUE(r.torso.valid);
  EXPECT_GT(r.torso.box.height, 0.f);
}
