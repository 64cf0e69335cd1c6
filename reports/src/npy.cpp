#include "hydroarc/reports/npy.hpp"

#include <bit>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <vector>

#include <fmt/format.h>

#include "hydroarc/reports/atomic_file.hpp"

namespace hydroarc::reports {

namespace {

constexpr char kMagic[] = "\x93NUMPY";  // 6 bytes, then the version 1.0
constexpr std::size_t kPrefix = 10;     // magic, major, minor, header length (uint16 LE)
constexpr std::string_view kFloat64 = std::endian::native == std::endian::little ? "<f8" : ">f8";

}  // namespace

std::string NpyHeader(std::span<const std::string_view> names, std::size_t rows) {
  std::string dict = "{'descr': [";
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (names[i].empty() || names[i].find_first_of("'\\\"") != std::string_view::npos)
      throw std::invalid_argument(fmt::format("npy: column name '{}' cannot be a field name", names[i]));
    dict += fmt::format("{}('{}', '{}')", i ? ", " : "", names[i], kFloat64);
  }
  dict += fmt::format("], 'fortran_order': False, 'shape': ({},), }}", rows);
  // The data starts on a multiple of 64 bytes; the dict ends with '\n' (the format's rule).
  const std::size_t total = (kPrefix + dict.size() + 1 + 63) / 64 * 64;
  const std::size_t length = total - kPrefix;
  if (length > 0xffff) throw std::invalid_argument("npy: too many columns for a version 1.0 header");
  dict.append(length - dict.size() - 1, ' ');
  dict += '\n';
  std::string h(kMagic, 6);
  h += '\x01';
  h += '\x00';
  h += static_cast<char>(length & 0xff);
  h += static_cast<char>(length >> 8);
  return h + dict;
}

void WriteNpy(const std::filesystem::path& path, std::span<const std::string_view> names,
              std::span<const double> row_major) {
  if (names.empty() || row_major.size() % names.size() != 0)
    throw std::invalid_argument(fmt::format("{}: {} values are not whole rows of {} columns", path.string(),
                                            row_major.size(), names.size()));
  AtomicFile file(path);
  file.Write(NpyHeader(names, row_major.size() / names.size()));
  file.Write({reinterpret_cast<const char*>(row_major.data()), row_major.size_bytes()});
  file.Commit();
}

Columns ReadNpy(const std::filesystem::path& path) {
  std::ifstream is(path, std::ios::binary);
  if (!is) throw std::runtime_error(fmt::format("{}: cannot open", path.string()));
  const std::string bytes{std::istreambuf_iterator<char>(is), std::istreambuf_iterator<char>()};
  const auto refuse = [&](const std::string& why) {
    return std::runtime_error(fmt::format("{}: not a hydroarc trace (.npy): {}", path.string(), why));
  };
  if (bytes.size() < kPrefix || bytes.compare(0, 6, kMagic, 6) != 0) throw refuse("no NumPy magic");
  if (bytes[6] != '\x01') throw refuse(fmt::format("format version {} (1.0 expected)", int(bytes[6])));
  const std::size_t length =
      static_cast<unsigned char>(bytes[8]) | static_cast<std::size_t>(static_cast<unsigned char>(bytes[9])) << 8;
  if (bytes.size() < kPrefix + length) throw refuse("the header is cut short");
  const std::string_view dict(bytes.data() + kPrefix, length);

  Columns c;
  const std::size_t descr = dict.find("'descr': [");
  const std::size_t descr_end = dict.find(']', descr);
  if (descr == std::string_view::npos || descr_end == std::string_view::npos) throw refuse("no list of fields");
  for (std::size_t at = descr + 10; at < descr_end;) {
    const std::size_t open = dict.find("('", at);
    if (open == std::string_view::npos || open > descr_end) break;
    const std::size_t close = dict.find('\'', open + 2);
    const std::string name(dict.substr(open + 2, close - open - 2));
    const std::string_view type = dict.substr(close, 9);  // "', '<f8')"
    if (type != fmt::format("', '{}')", kFloat64)) throw refuse(fmt::format("field '{}' is not a native float64", name));
    c.names.push_back(name);
    at = close + 9;
  }
  if (c.names.empty()) throw refuse("no fields");
  if (dict.find("'fortran_order': False") == std::string_view::npos) throw refuse("not in C order");
  const std::size_t shape = dict.find("'shape': (");
  if (shape == std::string_view::npos) throw refuse("no shape");
  std::size_t rows = 0;
  const char* p = dict.data() + shape + 10;
  for (; p < dict.data() + dict.size() && *p >= '0' && *p <= '9'; ++p) rows = rows * 10 + static_cast<std::size_t>(*p - '0');
  if (p + 2 > dict.data() + dict.size() || p[0] != ',' || p[1] != ')') throw refuse("not a one-dimensional array");

  const std::size_t columns = c.names.size();
  const std::size_t want = kPrefix + length + rows * columns * sizeof(double);
  if (bytes.size() != want)
    throw refuse(fmt::format("{} bytes, {} expected for {} rows of {} columns", bytes.size(), want, rows, columns));
  std::vector<double> values(rows * columns);
  std::memcpy(values.data(), bytes.data() + kPrefix + length, values.size() * sizeof(double));
  c.data.assign(columns, std::vector<double>(rows));
  for (std::size_t r = 0; r < rows; ++r)
    for (std::size_t j = 0; j < columns; ++j) c.data[j][r] = values[r * columns + j];
  return c;
}

}  // namespace hydroarc::reports
