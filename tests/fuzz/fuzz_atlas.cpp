// Atlas files through vdm::read_atlas_file and peek_atlas_cache_key. Each input is read twice:
// as it is (the magic, header and checksum checks), and with both checksums recomputed, so that
// mutations reach the dimension, section and layout code behind them (a fuzzer cannot forge a
// 64-bit checksum).
#include "fuzz_support.h"

#include <mesotile/vdm/atlas_file.h>
#include <mesotile/core/hash.h>

#include <cstdio>
#include <sstream>
#include <string>

namespace {

std::string hex(std::uint64_t v) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(v));
  return buf;
}

// The input with data_checksum and header_checksum set to what the reader computes; unchanged
// when it has no header end.
std::string with_checksums(const std::string& in) {
  const std::string end = "end_header\n";
  const std::size_t e = in.find(end);
  if (e == std::string::npos) return in;
  const std::string data = in.substr(e + end.size());
  std::istringstream lines(in.substr(0, e));
  std::string header, line;
  while (std::getline(lines, line)) {
    if (line.rfind("data_checksum = ", 0) == 0) line = "data_checksum = " + hex(mesotile::Hasher().bytes(data.data(), data.size()).digest());
    if (line.rfind("header_checksum = ", 0) == 0)
      line = "header_checksum = " + hex(mesotile::Hasher().bytes(header.data(), header.size()).digest());
    header += line;
    header += '\n';
  }
  return header + end + data;
}

void read(const std::string& bytes) {
  const auto path = mesotile::fuzz::write_input(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size(), "input.vdm");
  (void)mesotile::vdm::peek_atlas_cache_key(path);
  try {
    const mesotile::vdm::AtlasFile atlas = mesotile::vdm::read_atlas_file(path);
    (void)atlas.table.distance.size();
  } catch (const mesotile::Error&) {
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  read(bytes);
  const std::string fixed = with_checksums(bytes);
  if (fixed != bytes) read(fixed);
  return 0;
}
