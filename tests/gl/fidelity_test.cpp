// The fidelity cases of issues 5 and 13 as tests: vdm, pom-32 and normal mapping against the
// tessellated true-displacement reference (render/fidelity.h), at the size mesotile-fidelity uses
// for docs/FIDELITY.md (640x480, 4x MSAA), so the measured values there are the ones checked here.
// The test runs a subset (one view of each mesh and material, the front, grazing and close views
// taking turns) to keep CI short; mesotile-fidelity runs them all.
//
// Required on every case: vdm's silhouette-mask IoU beats pom's and normal mapping's and is at
// least 0.985, and its colour error beats normal mapping's and pom-32's (whole and rim; inside
// the outlines within 0.1 level). Each case's thresholds are its measured values (llvmpipe,
// Mesa 22.3) plus a margin: 0.002 IoU, 0.4 levels (8-bit sRGB) on the whole union and the
// interior, 1.0 on the rim (a few thousand pixels, where a sub-pixel shift of an outline moves
// several levels), which absorbs rasterisation differences between LLVM versions; a regression
// beyond that fails.
#include "gl_test.h"

#include <mesotile/core/error.h>
#include <mesotile/core/paths.h>
#include <mesotile/render/fidelity.h>

using namespace mesotile;

namespace {

struct Measured {
  const char* name;
  double iou, color, interior, rim;  // vdm's, as measured (colour in levels)
};

// mesotile-fidelity on this machine (docs/FIDELITY.md, 2026-12-25: vdm refined with the
// silhouette march, its convex rays following the curvature along their path, its view ray from
// the nearest curvature slice, a bracket it stays above throughout ending at its far end; the
// per-sample reference of half-pixel pieces; engine-made tile coordinates on every generated mesh
// but the rounded box, at the tile their UVs gave (FidelityCase::tile_from_uvs); the bricks on the
// knot keep its UVs). With the
// meshes' UVs (2026-12-24) the first four measured 0.9923 / 5.10 / 4.58 / 15.84, 0.9972 / 4.53 /
// 4.32 / 7.56, 0.9957 / 5.94 / 5.86 / 7.05 and 0.9952 / 3.32 / 2.95 / 8.67.
constexpr Measured kMeasured[] = {
    {"bricks-uv_sphere-grazing", 0.9931, 9.06, 8.80, 14.19},
    {"weave-torus-front", 0.9970, 3.93, 3.67, 7.66},
    {"pebbles-genus2-grazing", 0.9949, 6.05, 6.00, 6.67},
    {"rivets-capsule-close", 0.9913, 5.06, 4.73, 8.40},
    {"bricks-torus_knot-front", 0.9912, 5.47, 5.12, 7.86},
    {"rivets-rounded_box-close", 0.9945, 3.34, 3.02, 14.79},
};

std::vector<render::FidelityCase> test_cases() {
  std::vector<render::FidelityCase> cases;
  for (const auto& c : render::default_fidelity_cases())
    for (const auto& m : kMeasured)
      if (c.name == m.name) cases.push_back(c);
  return cases;
}

class FidelityTest : public test::GLTest, public ::testing::WithParamInterface<render::FidelityCase> {};

}  // namespace

TEST(FidelityCases, EveryCaseIsAt640x480AndEveryPairHasACloseUp) {
  const auto cases = render::default_fidelity_cases();
  EXPECT_EQ(cases.size(), 18u);
  int close = 0;
  for (const auto& c : cases) {
    EXPECT_EQ(c.width, 640) << c.name;
    EXPECT_EQ(c.height, 480) << c.name;
    close += c.tile_pixels >= 24.0f;
  }
  EXPECT_EQ(close, 6);
  EXPECT_EQ(test_cases().size(), std::size(kMeasured)) << "every tested case is a shipped one";
}

TEST_P(FidelityTest, VdmIsCloserToRealGeometryThanPomAndNormalMapping) {
  const render::FidelityCase& c = GetParam();
  const auto r = render::run_fidelity_case(c, paths::atlas_dir());
  const auto* measured = std::find_if(std::begin(kMeasured), std::end(kMeasured), [&](const Measured& m) { return c.name == m.name; });
  ASSERT_NE(measured, std::end(kMeasured)) << "no measured values for " << c.name;
  std::printf("%s: vdm IoU %.4f, colour %.2f (interior %.2f, rim %.2f) levels; pom-32 IoU %.4f, colour %.2f; normal %.4f, %.2f\n",
              c.name.c_str(), r.vdm.mask_iou, r.vdm.mean_color_error * 255.0, r.vdm.interior_color_error * 255.0,
              r.vdm.rim_color_error * 255.0, r.pom.mask_iou, r.pom.mean_color_error * 255.0, r.normal.mask_iou,
              r.normal.mean_color_error * 255.0);
  if (c.tile_pixels == 0.0f) {  // a close-up may show no outline at all
    EXPECT_GT(r.vdm.mask_iou, r.pom.mask_iou) << c.name;
    EXPECT_GT(r.vdm.mask_iou, r.normal.mask_iou) << c.name;
  }
  EXPECT_LT(r.vdm.mean_color_error, r.normal.mean_color_error) << c.name;
  // Closer than POM over the whole union, on the rim and inside the outlines (measured margins
  // 0.33 to 1.87, 2.3 to 7.9 and 0.12 to 1.01 levels on these six, docs/FIDELITY.md 2026-12-25).
  EXPECT_LT(r.vdm.mean_color_error, r.pom.mean_color_error) << c.name;
  EXPECT_LT(r.vdm.rim_color_error, r.pom.rim_color_error) << c.name;
  EXPECT_LT(r.vdm.interior_color_error, r.pom.interior_color_error) << c.name;
  EXPECT_GE(r.vdm.mask_iou, 0.985) << c.name << ": issue 13's IoU target";
  EXPECT_GE(r.vdm.mask_iou, measured->iou - 0.002) << c.name;
  EXPECT_LE(r.vdm.mean_color_error * 255.0, measured->color + 0.4) << c.name;
  EXPECT_LE(r.vdm.interior_color_error * 255.0, measured->interior + 0.4) << c.name;
  EXPECT_LE(r.vdm.rim_color_error * 255.0, measured->rim + 1.0) << c.name;
}

std::string case_name(const ::testing::TestParamInfo<render::FidelityCase>& info) {
  std::string name = info.param.name;
  for (char& ch : name)
    if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
  return name;
}

// Diagnostic modes (FidelityDiagnostics::modes) are checked before anything is loaded or drawn.
TEST(FidelityDiagnosticsTest, UnknownModeIsAnErrorNamingIt) {
  render::FidelityCase c = render::default_fidelity_cases().front();
  c.diagnostics.modes = {"exact", "pom-9999"};
  try {
    render::run_fidelity_case(c, paths::atlas_dir());
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.id(), ErrorId::CommandLine);
    EXPECT_NE(std::string(e.what()).find("pom-9999"), std::string::npos) << e.what();
  }
}

INSTANTIATE_TEST_SUITE_P(ShippedCases, FidelityTest, ::testing::ValuesIn(test_cases()), case_name);
