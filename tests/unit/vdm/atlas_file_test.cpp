#include "test_fields.h"

#include <mesotile/core/error.h>
#include <mesotile/core/file.h>
#include <mesotile/vdm/atlas_file.h>
#include <mesotile/vdm/bake.h>

#include <common/atlas_layout.h>

#include <gtest/gtest.h>

#include <cstring>

using namespace mesotile;
using namespace mesotile::vdm;

namespace {
fs::path scratch(const std::string& name) {
  const fs::path dir = fs::path(MESOTILE_TEST_BINARY_DIR) / "scratch" / "atlas_file_test";
  fs::create_directories(dir);
  fs::remove(dir / name);
  return dir / name;
}
struct Baked {
  ViewDependentTable table;
  CompressedTable compressed;
};
const Baked& baked() {
  static const Baked b = [] {
    BakeParameters p;
    p.texels = 8;
    p.polar_angles = 4;
    p.azimuths = 4;
    p.curvatures = 3;
    p.depth = 0.1;
    Baked out;
    out.table = bake_table(test::wavy_field(16, 8), p, test::threads(2));
    out.compressed = compress_table(out.table, 3);
    return out;
  }();
  return b;
}
ErrorId read_error(const fs::path& path) {
  try {
    read_atlas_file(path);
  } catch (const Error& e) {
    EXPECT_EQ(e.file(), path.string());
    return e.id();
  }
  ADD_FAILURE() << "read without an error";
  return ErrorId::InvalidValue;
}
}  // namespace

TEST(AtlasFile, RoundTripIsExact) {
  const fs::path path = scratch("round.vdm");
  write_atlas_file(path, "wavy", 0x1234abcdull, baked().table, &baked().compressed);
  const AtlasFile f = read_atlas_file(path);
  const ViewDependentTable& a = baked().table;
  const ViewDependentTable& b = f.table;
  EXPECT_EQ(f.name, "wavy");
  EXPECT_EQ(f.cache_key, 0x1234abcdull);
  EXPECT_EQ(b.dims.nx, a.dims.nx);
  EXPECT_EQ(b.dims.ny, 4);
  EXPECT_EQ(b.theta, a.theta);  // %.17g: exact
  EXPECT_EQ(b.curvature, a.curvature);
  EXPECT_EQ(b.depth, a.depth);
  EXPECT_EQ(b.coverage, a.coverage);
  for (std::size_t i = 0; i < a.distance.size(); ++i)
    ASSERT_NEAR(b.distance[i], a.distance[i], f.distance_scale / 65535 * 0.5 + 1e-7);
  ASSERT_TRUE(f.compressed);
  EXPECT_EQ(f.compressed->weights, baked().compressed.weights);
  EXPECT_EQ(f.compressed->components, baked().compressed.components);
  // The stored form is a fixed point: writing what was read gives the same bytes.
  const fs::path again = scratch("again.vdm");
  write_atlas_file(again, f.name, f.cache_key, f.table, &*f.compressed);
  EXPECT_EQ(read_binary_file(again), read_binary_file(path));
  EXPECT_EQ(peek_atlas_cache_key(path), 0x1234abcdull);
}

TEST(AtlasFile, GuttersHoldWrappedTexels) {
  const fs::path path = scratch("gutter.vdm");
  write_atlas_file(path, "g", 1, baked().table, nullptr);
  const std::vector<std::uint8_t> bytes = read_binary_file(path);
  const std::string text(bytes.begin(), bytes.end());
  const std::size_t start = text.find("end_header\n") + 11;
  const TableDimensions& d = baked().table.dims;
  const int w = MT_ATLAS_SLICE_WIDTH(d.nx, d.n_phi), h = MT_ATLAS_SLICE_HEIGHT(d.ny, d.n_theta);
  auto texel = [&](int c, int theta, int phi, int i, int j) {
    std::uint16_t v;
    const std::size_t k = (std::size_t(c) * h + MT_ATLAS_ROW(j, theta, d.ny)) * w + MT_ATLAS_COLUMN(i, phi, d.nx);
    std::memcpy(&v, bytes.data() + start + 2 * k, 2);
    return v;
  };
  for (int j = 0; j < d.ny; ++j) {
    EXPECT_EQ(texel(1, 2, 3, -1, j), texel(1, 2, 3, d.nx - 1, j));
    EXPECT_EQ(texel(1, 2, 3, d.nx + 1, j), texel(1, 2, 3, 1, j));
  }
  for (int i = 0; i < d.nx; ++i) EXPECT_EQ(texel(2, 1, 0, i, -2), texel(2, 1, 0, i, d.ny - 2));
}

TEST(AtlasFile, TruncatedCorruptAndWrongVersionFilesAreDetected) {
  const fs::path good = scratch("good.vdm");
  write_atlas_file(good, "x", 7, baked().table, &baked().compressed);
  const std::vector<std::uint8_t> bytes = read_binary_file(good);
  const std::string text(bytes.begin(), bytes.end());

  const fs::path truncated = scratch("truncated.vdm");
  write_file_atomic(truncated, std::span(bytes.data(), bytes.size() - 100));
  EXPECT_EQ(read_error(truncated), ErrorId::AtlasCorrupt);
  write_file_atomic(truncated, std::span(bytes.data(), 40));  // inside the header
  EXPECT_EQ(read_error(truncated), ErrorId::AtlasCorrupt);
  EXPECT_FALSE(peek_atlas_cache_key(truncated));

  const fs::path flipped = scratch("flipped.vdm");
  std::vector<std::uint8_t> bad = bytes;
  bad[bad.size() - 10] ^= 0x40;
  write_file_atomic(flipped, bad);
  EXPECT_EQ(read_error(flipped), ErrorId::AtlasCorrupt);

  bad = bytes;
  bad[text.find("depth = ") + 9] ^= 0x01;  // a header value
  write_file_atomic(flipped, bad);
  EXPECT_EQ(read_error(flipped), ErrorId::AtlasCorrupt);

  const fs::path version = scratch("version.vdm");
  std::string other = text;
  other.replace(other.find("format_version = 1"), 18, "format_version = 9");
  write_file_atomic(version, std::string_view(other));
  EXPECT_EQ(read_error(version), ErrorId::AtlasVersion);

  const fs::path junk = scratch("junk.vdm");
  write_file_atomic(junk, std::string_view("PNG\x89 not an atlas"));
  EXPECT_EQ(read_error(junk), ErrorId::AtlasCorrupt);
  EXPECT_EQ(read_error(scratch("missing.vdm")), ErrorId::FileNotFound);
}

TEST(AtlasFile, CacheKeyFollowsContentAndParameters) {
  BakeParameters p;
  const HeightField a = test::wavy_field(16, 16), b = test::wavy_field(16, 16, 1, 0);
  const std::uint64_t key = bake_cache_key(a, p);
  EXPECT_EQ(key, bake_cache_key(test::wavy_field(16, 16), p));
  EXPECT_NE(key, bake_cache_key(b, p));
  for (auto change : {+[](BakeParameters& q) { q.texels += 1; }, +[](BakeParameters& q) { q.depth *= 1.01; },
                      +[](BakeParameters& q) { q.compression_rank = 2; }, +[](BakeParameters& q) { q.curvature_max = 0.3; },
                      +[](BakeParameters& q) { q.march_step = 0.25; }}) {
    BakeParameters q = p;
    change(q);
    EXPECT_NE(bake_cache_key(a, q), key);
  }
}

TEST(AtlasFile, PreviewIsWritten) {
  const fs::path path = scratch("preview.png");
  write_atlas_preview(path, baked().table, 2);
  const Image img = read_image(path);
  const TableDimensions& d = baked().table.dims;
  EXPECT_EQ(img.width, MT_ATLAS_SLICE_WIDTH(d.nx, d.n_phi));
  EXPECT_EQ(img.height, MT_ATLAS_SLICE_HEIGHT(d.ny, d.n_theta));
}
