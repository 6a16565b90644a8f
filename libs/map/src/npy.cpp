#include <bit>
#include <cstdio>
#include <cstring>

#include "nav/map/planning_data.hpp"

namespace nav::map {

static_assert(std::endian::native == std::endian::little,
              "the .npy files are '<f4': a big-endian host would need byte swaps");

namespace {
constexpr char kMagic[] = "\x93NUMPY";
constexpr std::size_t kMagicSize = 6;
}  // namespace

std::string encode_npy(const NavGrid& grid) {
  std::string header = "{'descr': '<f4', 'fortran_order': False, 'shape': (" +
                       std::to_string(grid.height) + ", " + std::to_string(grid.width) + "), }";
  // numpy pads the header with spaces so the data starts 64-byte aligned, ending in '\n'.
  const std::size_t prefix = kMagicSize + 2 + 2;
  while ((prefix + header.size() + 1) % 64 != 0) header.push_back(' ');
  header.push_back('\n');
  std::string out(kMagic, kMagicSize);
  out.push_back('\x01');
  out.push_back('\x00');
  out.push_back(static_cast<char>(header.size() & 0xff));
  out.push_back(static_cast<char>((header.size() >> 8) & 0xff));
  out += header;
  const std::size_t data_bytes = grid.values.size() * sizeof(float);
  const std::size_t at = out.size();
  out.resize(at + data_bytes);
  if (data_bytes > 0) std::memcpy(out.data() + at, grid.values.data(), data_bytes);
  return out;
}

std::string decode_npy(const std::string& bytes, NavGrid& grid) {
  if (bytes.size() < 10 || bytes.compare(0, kMagicSize, kMagic, kMagicSize) != 0) {
    return "not a NumPy .npy file (bad magic)";
  }
  if (bytes[6] != '\x01' || bytes[7] != '\x00') return "not .npy format version 1.0";
  const std::size_t header_size =
      static_cast<unsigned char>(bytes[8]) |
      (static_cast<std::size_t>(static_cast<unsigned char>(bytes[9])) << 8);
  if (10 + header_size > bytes.size()) return "the .npy header is truncated";
  const std::string header = bytes.substr(10, header_size);
  // The header is a Python dict literal; read the three keys numpy writes.
  const auto value_of = [&header](const std::string& key) -> std::string {
    const std::size_t at = header.find("'" + key + "':");
    if (at == std::string::npos) return "";
    std::size_t from = at + key.size() + 3;
    while (from < header.size() && header[from] == ' ') ++from;
    if (from >= header.size()) return "";
    std::size_t to = std::string::npos;
    if (header[from] == '\'') {
      to = header.find('\'', from + 1);  // a quoted string, quotes kept
    } else if (header[from] == '(') {
      to = header.find(')', from);  // a tuple, parentheses kept
    } else {
      to = header.find_first_of(",}", from);  // a bare word: True, False
      return to == std::string::npos ? "" : header.substr(from, to - from);
    }
    return to == std::string::npos ? "" : header.substr(from, to - from + 1);
  };
  const std::string descr = value_of("descr");
  const std::string order = value_of("fortran_order");
  const std::string shape = value_of("shape");
  if (descr.empty() || order.empty() || shape.empty() || header.back() != '\n') {
    return "unexpected .npy header: " + header;
  }
  if (descr != "'<f4'") return "dtype " + descr + " where '<f4' (float32) is expected";
  if (order != "False") return "Fortran order where C order is expected";
  long long rows = -1, cols = -1;
  char tail = 0;
  if (std::sscanf(shape.c_str(), "(%lld, %lld%c", &rows, &cols, &tail) != 3 || tail != ')') {
    return "unexpected .npy shape " + shape;
  }
  if (rows != grid.height || cols != grid.width) {
    return "shape (" + std::to_string(rows) + ", " + std::to_string(cols) +
           ") where the manifest says (" + std::to_string(grid.height) + ", " +
           std::to_string(grid.width) + ")";
  }
  const std::size_t cells =
      static_cast<std::size_t>(grid.width) * static_cast<std::size_t>(grid.height);
  if (bytes.size() - 10 - header_size != cells * sizeof(float)) {
    return std::to_string(bytes.size() - 10 - header_size) + " data bytes for " +
           std::to_string(cells) + " float32 cells";
  }
  grid.values.resize(cells);
  if (cells > 0) std::memcpy(grid.values.data(), bytes.data() + 10 + header_size, cells * 4);
  return "";
}

}  // namespace nav::map
