// The loaders bound what they allocate from sizes read in files: a file claiming a huge size is
// refused before the allocation. This program replaces the global operator new to record the
// largest single request, so "before any allocation" is measured, not assumed.
#include "reliability.h"

#include <mesotile/scene/gltf.h>
#include <mesotile/vdm/atlas_file.h>

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <new>

namespace {
std::atomic<std::size_t> g_largest{0};

void* allocate(std::size_t n) {
  std::size_t seen = g_largest.load(std::memory_order_relaxed);
  while (n > seen && !g_largest.compare_exchange_weak(seen, n, std::memory_order_relaxed)) {
  }
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
}  // namespace

void* operator new(std::size_t n) { return allocate(n); }
void* operator new[](std::size_t n) { return allocate(n); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

using namespace mesotile;
using test::error_of;

namespace {

constexpr std::size_t kSmall = std::size_t(64) << 20;  // no allocation above 64 MiB

// 4 vertices in a BIN chunk; `json_fix` rewrites the JSON before it is packed.
std::vector<std::uint8_t> quad_glb(const std::string& buffer_length, const std::string& count, const std::string& view_length = "48") {
  std::vector<std::uint8_t> bin(48, 0);
  const std::string json = std::string(R"({"asset":{"version":"2.0"},"scene":0,"scenes":[{"nodes":[0]}],"nodes":[{"mesh":0}],)") +
                           R"("meshes":[{"primitives":[{"attributes":{"POSITION":0}}]}],)" + R"("buffers":[{"byteLength":)" +
                           buffer_length + "}]," + R"("bufferViews":[{"buffer":0,"byteLength":)" + view_length + "}]," +
                           R"("accessors":[{"bufferView":0,"componentType":5126,"type":"VEC3","count":)" + count + "}]}";
  return test::glb(json, bin);
}

}  // namespace

TEST(Limits, GlbClaimingAHundredGigabyteBufferIsRefusedBeforeAllocating) {
  const fs::path dir = test::scratch("limits_glb_buffer");
  const fs::path path = test::write_bytes(dir / "huge_buffer.glb", quad_glb("100000000000", "4", "100000000000"));
  g_largest = 0;
  const ErrorId id = error_of([&] { scene::load_gltf(path); });
  EXPECT_TRUE(id == ErrorId::GltfParse || id == ErrorId::GltfInvalid) << error_id_name(id);
  EXPECT_LT(g_largest.load(), kSmall);
}

TEST(Limits, GlbAccessorClaimingTenBillionVerticesIsRefusedBeforeAllocating) {
  const fs::path dir = test::scratch("limits_glb_count");
  const fs::path path = test::write_bytes(dir / "huge_count.glb", quad_glb("48", "10000000000"));
  g_largest = 0;
  std::string what;
  EXPECT_EQ(error_of([&] { scene::load_gltf(path); }, &what), ErrorId::GltfInvalid);
  EXPECT_NE(what.find("POSITION"), std::string::npos) << what;
  EXPECT_LT(g_largest.load(), kSmall);
}

TEST(Limits, StrideTimesCountThatWrapsAroundIsRefused) {
  // 2^62 + 1 elements with a 4-byte stride: stride * (count - 1) wraps to 0 in 64 bits.
  const fs::path dir = test::scratch("limits_wrap");
  const fs::path path = test::write_bytes(dir / "wrap.glb", quad_glb("48", "4611686018427387905"));
  g_largest = 0;
  const ErrorId id = error_of([&] { scene::load_gltf(path); });
  EXPECT_TRUE(id == ErrorId::GltfParse || id == ErrorId::GltfInvalid) << error_id_name(id);
  EXPECT_LT(g_largest.load(), kSmall);
}

TEST(Limits, AccessorWithoutBufferViewCannotClaimMoreElementsThanTheBuffersHold) {
  const fs::path dir = test::scratch("limits_no_view");
  std::vector<std::uint8_t> bin(48, 0);
  const std::string json = R"({"asset":{"version":"2.0"},"scene":0,"scenes":[{"nodes":[0]}],"nodes":[{"mesh":0}],)"
                           R"("meshes":[{"primitives":[{"attributes":{"POSITION":0}}]}],"buffers":[{"byteLength":48}],)"
                           R"("accessors":[{"componentType":5126,"type":"VEC3","count":1000000000000}]})";
  const fs::path path = test::write_bytes(dir / "zeros.glb", test::glb(json, bin));
  g_largest = 0;
  std::string what;
  EXPECT_EQ(error_of([&] { scene::load_gltf(path); }, &what), ErrorId::GltfInvalid);
  EXPECT_NE(what.find("no bufferView"), std::string::npos) << what;
  EXPECT_LT(g_largest.load(), kSmall);
}

TEST(Limits, ImageClaimingHugeSizeIsRefusedBeforeAllocating) {
  const fs::path dir = test::scratch("limits_image");
  const fs::path path = test::write_bytes(dir / "huge.png", test::png_header(200000, 200000));
  g_largest = 0;
  EXPECT_EQ(error_of([&] { read_image(path); }), ErrorId::ImageRead);
  EXPECT_LT(g_largest.load(), kSmall);
}

namespace {

// Overwrites the value of the first header attribute NAME of type TYPE in an EXR file's bytes.
void patch_exr_attribute(std::vector<std::uint8_t>& bytes, const std::string& name, const std::string& type,
                         const std::vector<std::uint8_t>& value) {
  std::string key = name;
  key += '\0';
  key += type;
  key += '\0';
  const auto at = std::search(bytes.begin(), bytes.end(), key.begin(), key.end());
  ASSERT_NE(at, bytes.end()) << "no attribute " << name;
  const std::size_t value_at = std::size_t(at - bytes.begin()) + key.size() + 4;
  ASSERT_EQ(bytes[value_at - 4], value.size()) << name;
  std::copy(value.begin(), value.end(), bytes.begin() + std::ptrdiff_t(value_at));
}

std::vector<std::uint8_t> le32(std::initializer_list<std::int32_t> values) {
  std::vector<std::uint8_t> out;
  for (const std::int32_t v : values)
    for (int b = 0; b < 4; ++b) out.push_back(std::uint8_t(std::uint32_t(v) >> (8 * b)));
  return out;
}

}  // namespace

// An EXR whose header claims a 16384 x 16384 window with one scanline per chunk: within the side
// and pixel limits (2^28 floats is 1 GiB), but the file would have to hold a 128 KiB chunk offset
// table. Refused on the header, naming the chunks, before OpenEXR is asked to open it and before
// anything large is allocated. (A 1 x 2^28 window, this test's first, is now refused on its side.)
TEST(Limits, ExrClaimingAnOffsetTableLargerThanTheFileIsRefusedBeforeAllocating) {
  const fs::path dir = test::scratch("limits_exr");
  Image small(4, 4, 1);
  write_exr(dir / "small.exr", small);
  std::vector<std::uint8_t> bytes = test::read_bytes(dir / "small.exr");
  patch_exr_attribute(bytes, "dataWindow", "box2i", le32({0, 0, 16383, 16383}));
  patch_exr_attribute(bytes, "compression", "compression", {0});
  const fs::path path = test::write_bytes(dir / "tall.exr", bytes);
  g_largest = 0;
  std::string what;
  EXPECT_EQ(error_of([&] { read_image(path); }, &what), ErrorId::ImageRead);
  EXPECT_NE(what.find("chunks"), std::string::npos) << what;
  EXPECT_LT(g_largest.load(), kSmall);

  // A window 16777216 x 1 (64 MiB as float, within a 64 MiB budget) with zip blocks: OpenImageIO
  // allocated 16 GiB to read it (found by fuzzing), OpenEXR 1 GiB of line buffers to open it.
  // Refused on its width, from the header, before OpenEXR opens it.
  patch_exr_attribute(bytes, "dataWindow", "box2i", le32({-16777216, -1, -1, -1}));
  patch_exr_attribute(bytes, "compression", "compression", {3});
  const fs::path long_row = test::write_bytes(dir / "long_row.exr", bytes);
  g_largest = 0;
  EXPECT_EQ(error_of([&] { read_image(long_row, std::uint64_t(64) << 20); }, &what), ErrorId::ImageRead);
  EXPECT_NE(what.find("EXR data window of 16777216 x 1 pixels"), std::string::npos) << what;
  EXPECT_NE(what.find("at most 32768 pixels a side"), std::string::npos) << what;
  EXPECT_LT(g_largest.load(), kSmall);

  // A window over the pixel limit is refused on the header too, naming its size.
  patch_exr_attribute(bytes, "dataWindow", "box2i", le32({0, 0, 65535, 65535}));
  const fs::path wide = test::write_bytes(dir / "wide.exr", bytes);
  g_largest = 0;
  EXPECT_EQ(error_of([&] { read_image(wide); }, &what), ErrorId::ImageRead);
  EXPECT_NE(what.find("65536 x 65536"), std::string::npos) << what;
  EXPECT_LT(g_largest.load(), kSmall);
}
