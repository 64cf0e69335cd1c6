#pragma once
// The one parser of the integers a user types (counts, seeds, shards): the whole text, in
// decimal, within an accepted range, else a message that gives the range. CLI11's own
// conversion saturates (2^64 became 2^64 - 1) and std::stoll takes a prefix, so neither is used.

#include <charconv>
#include <concepts>
#include <cstdint>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>

#include <fmt/format.h>

namespace hydroarc {

/// The largest value a TOML file can hold: every seed and count a sweep writes to sweep.toml
/// or shard.toml must read back.
inline constexpr std::int64_t kTomlIntegerMax = std::numeric_limits<std::int64_t>::max();

/// `text` as an integer in [lo, hi]: decimal digits with an optional leading '-', nothing else
/// (no space, sign '+', prefix or fraction); nullopt when it is not one or lies outside.
template <std::integral T> std::optional<T> ToInteger(std::string_view text, T lo, T hi) {
  T v{};
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, v);  // out of T's range: result_out_of_range
  if (text.empty() || ec != std::errc() || ptr != end || v < lo || v > hi) return std::nullopt;
  return v;
}

/// Why `text` is refused, with the accepted range: "'2^64' is not an integer in [1, 9223372036854775807]".
template <std::integral T> std::string IntegerRefusal(std::string_view text, T lo, T hi) {
  return fmt::format("'{}' is not an integer in [{}, {}]", text, lo, hi);
}

/// ToInteger, or std::invalid_argument "WHAT: 'TEXT' is not an integer in [LO, HI]".
template <std::integral T> T ParseInteger(std::string_view text, std::string_view what, T lo, T hi) {
  if (const std::optional<T> v = ToInteger(text, lo, hi)) return *v;
  throw std::invalid_argument(fmt::format("{}: {}", what, IntegerRefusal(text, lo, hi)));
}

}  // namespace hydroarc
