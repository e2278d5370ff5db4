// A validating reader over one JSON object of a scene file: typed getters with defaults and
// ranges, every key consumed or reported as unknown with a "did you mean" suggestion (in the
// spirit of pbrt's ReportUnused). All errors go to one Diagnostics, located by JSON pointer.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "pipeline/input_error.hpp"
#include "base/vec.hpp"

namespace meniscus::pipeline {

using Json = nlohmann::json;

/// Closest candidate to `word` by edit distance, or "" when none is close enough to be a typo.
std::string suggest(const std::string& word, const std::vector<std::string>& candidates);
/// A number as an error shows it (1e-3, 0.125).
std::string format_number(double x);
/// A value from the scene echoed in an error, quoted and cut to a short prefix ("abc...") so
/// that no error line grows with the input.
std::string echo_value(const std::string& value);
/// A file path echoed in an error: its middle cut out ("start.../name.ext") when it is long,
/// so that the line stays short and still names the file.
std::string echo_path(const std::string& path);

struct Range {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false;  ///< lo itself is not allowed (e.g. "> 0")
};
inline Range positive() { return {0.0, std::numeric_limits<double>::infinity(), true}; }
inline Range non_negative() { return {0.0, std::numeric_limits<double>::infinity(), false}; }

class ObjectReader {
 public:
  /// Reads `value` at `pointer`; reports an error (and reads nothing) if it is not an object.
  ObjectReader(const Json* value, std::string pointer, Diagnostics& diag);

  bool valid() const { return object_ != nullptr; }
  bool has(const std::string& key) const;
  const std::string& pointer() const { return pointer_; }
  std::string pointer_of(const std::string& key) const;

  double number(const std::string& key, double fallback, Range range = {});
  std::optional<double> required_number(const std::string& key, Range range = {});
  int integer(const std::string& key, int fallback, int lo, int hi);
  std::optional<int> required_integer(const std::string& key, int lo, int hi);
  bool boolean(const std::string& key, bool fallback);
  std::optional<std::string> required_string(const std::string& key);
  std::string string(const std::string& key, const std::string& fallback);
  /// One of `choices`; an unknown value is reported with a suggestion.
  std::string choice(const std::string& key, const std::vector<std::string>& choices,
                     const std::string& fallback);
  std::optional<std::string> required_choice(const std::string& key,
                                             const std::vector<std::string>& choices);
  Vec3 vec3(const std::string& key, const Vec3& fallback, Range range = {});
  std::optional<Vec3> required_vec3(const std::string& key, Range range = {});
  /// Array of `n` numbers; n = 0 accepts any length.
  std::optional<std::vector<double>> numbers(const std::string& key, size_t n, Range range = {});
  /// A child object; invalid() if absent (no error) or not an object (error).
  ObjectReader object(const std::string& key);
  /// A child array; nullptr if absent (no error) or not an array (error).
  const Json* array(const std::string& key);

  /// Reports every key that no getter asked for. Call once, after reading.
  void finish();
  void error(const std::string& key, const std::string& what) { diag_.error(pointer_of(key), what); }

 private:
  const Json* take(const std::string& key);
  std::optional<double> to_number(const Json& v, const std::string& where, Range range);

  const Json* object_ = nullptr;
  std::string pointer_;
  Diagnostics& diag_;
  std::set<std::string> used_;
};

/// Parses JSON text; a syntax error becomes an InputError naming file:line:column.
Json parse_json_text(const std::string& text, const std::string& source);

}  // namespace meniscus::pipeline
