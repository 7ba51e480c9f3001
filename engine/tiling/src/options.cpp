#include <mesotile/tiling/tiling.h>

namespace mesotile::tiling {

const char* tiling_mode_name(TilingMode mode) { return mode == TilingMode::Auto ? "auto" : "uv"; }

const char* alignment_name(Alignment align) {
  switch (align) {
    case Alignment::Smooth: return "smooth";
    case Alignment::Curvature: return "curvature";
    case Alignment::Up: return "up";
  }
  return "smooth";
}

const char* hard_edges_name(HardEdges hard_edges) {
  switch (hard_edges) {
    case HardEdges::Auto: return "auto";
    case HardEdges::Cut: return "cut";
    case HardEdges::Continue: return "continue";
  }
  return "auto";
}

std::optional<TilingMode> parse_tiling_mode(std::string_view name) {
  if (name == "auto") return TilingMode::Auto;
  if (name == "uv") return TilingMode::Uv;
  return std::nullopt;
}

std::optional<Alignment> parse_alignment(std::string_view name) {
  for (Alignment a : {Alignment::Smooth, Alignment::Curvature, Alignment::Up})
    if (name == alignment_name(a)) return a;
  return std::nullopt;
}

std::optional<HardEdges> parse_hard_edges(std::string_view name) {
  for (HardEdges h : {HardEdges::Auto, HardEdges::Cut, HardEdges::Continue})
    if (name == hard_edges_name(h)) return h;
  return std::nullopt;
}

}  // namespace mesotile::tiling
