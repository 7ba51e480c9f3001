#include <mesotile/core/error.h>
#include <mesotile/core/log.h>
#include <mesotile/image/image.h>
#include <mesotile/material/bake_material.h>
#include <mesotile/vdm/atlas_file.h>

#include <chrono>

namespace mesotile::material {

fs::path atlas_path(const Material& m, const fs::path& out_dir) { return out_dir / (m.name + ".vdm"); }

BakeOutcome bake_material(const Material& m, const BakeRequest& request) {
  const auto start = std::chrono::steady_clock::now();
  auto seconds_since = [](auto t0) { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
  BakeOutcome out;
  out.name = m.name;
  out.atlas = atlas_path(m, request.out_dir);
  out.preview = request.out_dir / (m.name + ".preview.png");
  if (!m.textures.normal_map) out.normal_map = request.out_dir / (m.name + ".normal.png");

  const vdm::HeightField field = vdm::load_height_field(m.mesostructure.height_map, m.mesostructure.height);
  const vdm::BakeParameters& params = m.bake.parameters;
  out.dims = vdm::table_dimensions(params, field.width(), field.height());
  out.rays = vdm::bake_ray_count(out.dims);
  out.memory_bytes = vdm::bake_memory_bytes(out.dims, params.compression_rank);
  out.cache_key = vdm::bake_cache_key(field, params);
  const int preview_slice = vdm::curvature_zero_index(out.dims.n_c);

  std::error_code ec;
  if (!request.force && fs::exists(out.atlas, ec)) {
    const auto key = vdm::peek_atlas_cache_key(out.atlas);
    if (key && *key == out.cache_key) {
      try {
        const vdm::AtlasFile cached = vdm::read_atlas_file(out.atlas);  // every checksum verified
        out.cache_hit = true;
        out.reason = "up to date";
        if (cached.compressed) out.compression = vdm::measure_compression(cached.table, *cached.compressed);
        if (!fs::exists(out.preview, ec)) vdm::write_atlas_preview(out.preview, cached.table, preview_slice);
        if (!out.normal_map.empty() && !fs::exists(out.normal_map, ec))
          write_png8(out.normal_map, vdm::normal_map_from_height(field, params.depth));
        out.total_seconds = seconds_since(start);
        return out;
      } catch (const Error& e) {
        log::warn(out.atlas.string(), ": cached atlas unusable, rebaking: ", e.what());
        out.reason = "cached atlas corrupt";
      }
    } else {
      out.reason = key ? "inputs changed" : "cached atlas unreadable";
    }
  } else {
    out.reason = request.force ? "forced" : "no atlas yet";
  }

  // Refused here, before the table is allocated, naming the material file.
  vdm::check_memory_budget(out.dims, params.compression_rank, m.bake.memory_budget_mb << 20, m.file.string());
  vdm::BakeOptions options;
  options.threads = request.threads;
  options.memory_budget_bytes = m.bake.memory_budget_mb << 20;
  options.progress = request.progress;
  options.cancel = request.cancel;
  const auto bake_start = std::chrono::steady_clock::now();
  const vdm::ViewDependentTable table = vdm::bake_table(field, params, options);
  out.bake_seconds = seconds_since(bake_start);

  std::optional<vdm::CompressedTable> compressed;
  if (params.compression_rank > 0) {
    compressed = vdm::compress_table(table, params.compression_rank);
    out.compression = vdm::measure_compression(table, *compressed);
  }
  if (request.cancel && request.cancel->load()) throw Error(ErrorId::Cancelled, m.file.string(), "bake cancelled");
  // Derived outputs first, the atlas last: a present atlas means a complete bake.
  vdm::write_atlas_preview(out.preview, table, preview_slice);
  if (!out.normal_map.empty()) write_png8(out.normal_map, vdm::normal_map_from_height(field, params.depth));
  vdm::write_atlas_file(out.atlas, m.name, out.cache_key, table, compressed ? &*compressed : nullptr);
  out.total_seconds = seconds_since(start);
  return out;
}

}  // namespace mesotile::material
