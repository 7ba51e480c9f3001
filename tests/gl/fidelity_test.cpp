// The fidelity cases of issue 5 as tests: vdm, pom-32 and normal mapping against the
// true-displacement reference (render/fidelity.h), at the size mesotile-fidelity uses for
// docs/FIDELITY.md (320x240, 4x MSAA), so the measured values there are the ones checked here.
//
// Required on every case: vdm's silhouette-mask IoU beats pom's and normal mapping's, and its
// colour error beats normal mapping's. Each case's thresholds are its measured values (llvmpipe,
// Mesa 22.3) plus a margin of 0.002 IoU and 0.4 colour levels (8-bit sRGB), which absorbs
// rasterisation differences between LLVM versions; a regression beyond that fails.
#include "gl_test.h"

#include <mesotile/core/paths.h>
#include <mesotile/render/fidelity.h>

using namespace mesotile;

namespace {

struct Measured {
  const char* name;
  double iou, color;  // vdm's, as measured
  // Inside the silhouettes vdm's colour beats normal mapping's: on every shipped case; not on
  // the shared torus knot with engine-made coordinates (vdm 18.08 / 16.88 levels against normal
  // mapping's 17.81 / 16.56), where its 64x64 table loses detail that the full-resolution map
  // keeps: what issue 13 (fidelity beyond POM) is about. Its silhouettes still beat both.
  bool beats_normal_inside = true;
};

// mesotile-fidelity on this machine (docs/FIDELITY.md).
constexpr Measured kMeasured[] = {
    {"bricks-uv_sphere-front", 0.9906, 10.47},  {"bricks-uv_sphere-grazing", 0.9878, 9.14},
    {"weave-torus-front", 0.9922, 11.49},       {"weave-torus-grazing", 0.9910, 9.39},
    {"rivets-rounded_box-front", 0.9878, 5.94}, {"rivets-rounded_box-grazing", 0.9807, 5.14},
    {"pebbles-genus2-front", 0.9929, 15.43},    {"pebbles-genus2-grazing", 0.9907, 12.45},
    {"bricks-torus_knot-front", 0.9818, 11.35}, {"bricks-torus_knot-grazing", 0.9859, 9.97},
    {"rivets-capsule-front", 0.9718, 6.97},     {"rivets-capsule-grazing", 0.9743, 6.61},
    // Engine-made tile coordinates on third-party models (shared_fidelity_cases).
    {"bricks-spot-auto-front", 0.9840, 13.21},  {"bricks-spot-auto-grazing", 0.9821, 13.35},
    {"bricks-torusknot-auto-front", 0.9726, 18.08, false}, {"bricks-torusknot-auto-grazing", 0.9727, 16.88, false},
};

class FidelityTest : public test::GLTest, public ::testing::WithParamInterface<render::FidelityCase> {};

}  // namespace

TEST_P(FidelityTest, VdmIsCloserToRealGeometryThanPomAndNormalMapping) {
  const render::FidelityCase& c = GetParam();
  const auto r = render::run_fidelity_case(c, paths::atlas_dir());
  const auto* measured = std::find_if(std::begin(kMeasured), std::end(kMeasured), [&](const Measured& m) { return c.name == m.name; });
  ASSERT_NE(measured, std::end(kMeasured)) << "no measured values for " << c.name;
  EXPECT_GT(r.vdm.mask_iou, r.pom.mask_iou) << c.name;
  EXPECT_GT(r.vdm.mask_iou, r.normal.mask_iou) << c.name;
  if (measured->beats_normal_inside) {
    EXPECT_LT(r.vdm.mean_color_error, r.normal.mean_color_error) << c.name;
  }
  EXPECT_GE(r.vdm.mask_iou, 0.97) << c.name << ": the IoU target";
  EXPECT_GE(r.vdm.mask_iou, measured->iou - 0.002) << c.name;
  EXPECT_LE(r.vdm.mean_color_error * 255.0, measured->color + 0.4) << c.name;
}

std::string case_name(const ::testing::TestParamInfo<render::FidelityCase>& info) {
  std::string name = info.param.name;
  for (char& ch : name)
    if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
  return name;
}

INSTANTIATE_TEST_SUITE_P(ShippedCases, FidelityTest, ::testing::ValuesIn(render::default_fidelity_cases()), case_name);
// Third-party models with engine-made coordinates (none, and so no test, without ../shared/assets).
INSTANTIATE_TEST_SUITE_P(SharedModels, FidelityTest, ::testing::ValuesIn(render::shared_fidelity_cases()), case_name);
GTEST_ALLOW_UNINSTANTIATED_PARAMETERIZED_TEST(FidelityTest);
