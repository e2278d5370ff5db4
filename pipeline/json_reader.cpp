// Validating JSON object reader: typed, ranged getters, unknown-key and typo reports.
#include "pipeline/json_reader.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace meniscus::pipeline {
namespace {

size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diag = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

std::string type_name(const Json& v) {
  if (v.is_number()) return "a number";
  if (v.is_string()) return "a string";
  if (v.is_boolean()) return "a boolean";
  if (v.is_array()) return "an array";
  if (v.is_object()) return "an object";
  return "null";
}

std::string describe(const Range& r) {
  const bool lo = std::isfinite(r.lo), hi = std::isfinite(r.hi);
  if (lo && hi) return std::string("a number in ") + (r.lo_open ? "(" : "[") + format_number(r.lo) + ", " + format_number(r.hi) + "]";
  if (lo) return std::string("a number ") + (r.lo_open ? "> " : ">= ") + format_number(r.lo);
  if (hi) return "a number <= " + format_number(r.hi);
  return "a finite number";
}

// Control characters as \u00XX, so that a key or value echoed in an error stays on its line.
std::string printable(const std::string& text) {
  std::string out;
  for (char c : text) {
    const auto u = static_cast<unsigned char>(c);
    if (u >= 0x20 && u != 0x7F) {
      out += c;
      continue;
    }
    char code[8];
    std::snprintf(code, sizeof code, "\\u%04X", u);
    out += code;
  }
  return out;
}

std::string escape_token(const std::string& key) {
  std::string out;
  for (char c : printable(key)) {
    if (c == '~') out += "~0";
    else if (c == '/') out += "~1";
    else out += c;
  }
  return out;
}

// nlohmann's message without its "syntax error while parsing value - " preamble, its quoted
// runs ('last read: ...', an overflowing number's digits) cut like echoed values and the rest
// capped, so that a JSON error stays one line under 200 characters with its file:line:column.
std::string shorten_json_error(std::string what) {
  constexpr size_t kMaxQuoted = 24, kMaxDetail = 110;
  if (what.starts_with("syntax error")) {
    const size_t dash = what.find(" - ");
    if (dash != std::string::npos) what.erase(0, dash + 3);
  }
  std::string out;
  for (size_t i = 0; i < what.size();) {
    const size_t open = what.find('\'', i);
    const size_t close = open == std::string::npos ? open : what.find('\'', open + 1);
    if (close == std::string::npos) {
      out.append(what, i, std::string::npos);
      break;
    }
    out.append(what, i, open + 1 - i);
    const std::string quoted = what.substr(open + 1, close - open - 1);
    out += quoted.size() <= kMaxQuoted ? quoted : quoted.substr(0, kMaxQuoted) + "...";
    out += '\'';
    i = close + 1;
  }
  return out.size() <= kMaxDetail ? out : out.substr(0, kMaxDetail) + "...";
}


// The choices as "a", "b", ...; a long list ends in "..." with its size, so that an error line
// stays under 200 characters.
std::string quoted_list(const std::vector<std::string>& v) {
  constexpr size_t kMax = 60;
  std::string s;
  for (size_t i = 0; i < v.size(); ++i) {
    std::string item = i ? ", \"" : "\"";
    item.append(v[i]).append("\"");
    if (s.size() + item.size() > kMax) return s.append(", ... (").append(std::to_string(v.size())).append(" in all)");
    s += item;
  }
  return s;
}

}  // namespace

std::string format_number(double x) {
  std::ostringstream s;
  s << x;
  return s.str();
}

std::string echo_value(const std::string& value) {
  constexpr size_t kMax = 24;
  const std::string shown = printable(value);
  std::string out = "\"";
  if (shown.size() <= kMax) return out.append(shown).append("\"");
  size_t cut = kMax;
  while (cut > 0 && (static_cast<unsigned char>(shown[cut]) & 0xC0) == 0x80) --cut;  // not inside a UTF-8 character
  const size_t escape = cut > 0 ? shown.rfind("\\u", cut - 1) : std::string::npos;  // nor inside a \u00XX
  if (escape != std::string::npos && escape + 6 > cut) cut = escape;
  return out.append(shown, 0, cut).append("...\" (").append(std::to_string(value.size())).append(" characters)");
}

std::string echo_path(const std::string& path) {
  constexpr size_t kHead = 24, kTail = 40;
  const std::string shown = printable(path);
  if (shown.size() <= kHead + kTail + 3) return shown;
  size_t head = kHead, tail = shown.size() - kTail;
  while (head > 0 && (static_cast<unsigned char>(shown[head]) & 0xC0) == 0x80) --head;  // UTF-8 boundaries
  while (tail < shown.size() && (static_cast<unsigned char>(shown[tail]) & 0xC0) == 0x80) ++tail;
  return shown.substr(0, head) + "..." + shown.substr(tail);
}

std::string suggest(const std::string& word, const std::vector<std::string>& candidates) {
  std::string best;
  size_t best_d = std::max<size_t>(2, word.size() / 3) + 1;
  for (const auto& c : candidates) {
    const size_t d = edit_distance(word, c);
    if (d < best_d) best_d = d, best = c;
  }
  return best;
}

ObjectReader::ObjectReader(const Json* value, std::string pointer, Diagnostics& diag)
    : pointer_(std::move(pointer)), diag_(diag) {
  if (value == nullptr) return;
  if (!value->is_object()) {
    diag_.error(pointer_.empty() ? "/" : pointer_, "expected an object, got " + type_name(*value));
    return;
  }
  object_ = value;
}

bool ObjectReader::has(const std::string& key) const { return object_ && object_->contains(key); }

std::string ObjectReader::pointer_of(const std::string& key) const {
  // A long key (it is part of every error about it) is cut like an echoed value.
  const std::string token = escape_token(key);
  return pointer_ + "/" + (token.size() <= 24 ? token : token.substr(0, 24) + "...");
}

const Json* ObjectReader::take(const std::string& key) {
  used_.insert(key);
  if (!object_) return nullptr;
  auto it = object_->find(key);
  return it == object_->end() ? nullptr : &*it;
}

std::optional<double> ObjectReader::to_number(const Json& v, const std::string& where, Range r) {
  if (!v.is_number()) {
    diag_.error(where, "expected " + describe(r) + ", got " + type_name(v));
    return std::nullopt;
  }
  const double x = v.get<double>();
  const bool below = r.lo_open ? !(x > r.lo) : !(x >= r.lo);
  if (!std::isfinite(x) || below || !(x <= r.hi)) {
    diag_.error(where, "expected " + describe(r) + ", got " + format_number(x));
    return std::nullopt;
  }
  return x;
}

double ObjectReader::number(const std::string& key, double fallback, Range range) {
  const Json* v = take(key);
  if (!v) return fallback;
  return to_number(*v, pointer_of(key), range).value_or(fallback);
}

std::optional<double> ObjectReader::required_number(const std::string& key, Range range) {
  const Json* v = take(key);
  if (!v) {
    if (object_) error(key, "missing; expected " + describe(range));
    return std::nullopt;
  }
  return to_number(*v, pointer_of(key), range);
}

std::optional<int> ObjectReader::required_integer(const std::string& key, int lo, int hi) {
  const Json* v = take(key);
  const std::string expect =
      "an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  if (!v) {
    if (object_) error(key, "missing; expected " + expect);
    return std::nullopt;
  }
  if (!v->is_number() || (!v->is_number_integer() && v->get<double>() != std::floor(v->get<double>()))) {
    error(key, "expected " + expect + ", got " + (v->is_number() ? format_number(v->get<double>()) : type_name(*v)));
    return std::nullopt;
  }
  const double x = v->get<double>();
  if (x < lo || x > hi) {
    error(key, "expected " + expect + ", got " + format_number(x));
    return std::nullopt;
  }
  return static_cast<int>(x);
}

int ObjectReader::integer(const std::string& key, int fallback, int lo, int hi) {
  if (!has(key)) {
    used_.insert(key);
    return fallback;
  }
  return required_integer(key, lo, hi).value_or(fallback);
}

bool ObjectReader::boolean(const std::string& key, bool fallback) {
  const Json* v = take(key);
  if (!v) return fallback;
  if (!v->is_boolean()) {
    error(key, "expected true or false, got " + type_name(*v));
    return fallback;
  }
  return v->get<bool>();
}

std::optional<std::string> ObjectReader::required_string(const std::string& key) {
  const Json* v = take(key);
  if (!v) {
    if (object_) error(key, "missing; expected a string");
    return std::nullopt;
  }
  if (!v->is_string() || v->get<std::string>().empty()) {
    error(key, "expected a non-empty string, got " + (v->is_string() ? "\"\"" : type_name(*v)));
    return std::nullopt;
  }
  return v->get<std::string>();
}

std::string ObjectReader::string(const std::string& key, const std::string& fallback) {
  if (!has(key)) {
    used_.insert(key);
    return fallback;
  }
  return required_string(key).value_or(fallback);
}

std::optional<std::string> ObjectReader::required_choice(const std::string& key,
                                                         const std::vector<std::string>& choices) {
  const Json* v = take(key);
  if (!v) {
    if (object_) error(key, "missing; expected one of " + quoted_list(choices));
    return std::nullopt;
  }
  if (!v->is_string()) {
    error(key, "expected one of " + quoted_list(choices) + ", got " + type_name(*v));
    return std::nullopt;
  }
  const std::string s = v->get<std::string>();
  if (std::find(choices.begin(), choices.end(), s) != choices.end()) return s;
  const std::string guess = suggest(s, choices), list = quoted_list(choices);
  // A long list cut short says little next to a guess, and both together overflow the line.
  const bool cut = list.ends_with(" in all)");
  if (guess.empty()) error(key, echo_value(s) + " is not one of " + list);
  else if (cut) error(key, echo_value(s) + " is not one of the " + std::to_string(choices.size()) + " choices; did you mean \"" + guess + "\"?");
  else error(key, echo_value(s) + " is not one of " + list + "; did you mean \"" + guess + "\"?");
  return std::nullopt;
}

std::string ObjectReader::choice(const std::string& key, const std::vector<std::string>& choices,
                                 const std::string& fallback) {
  if (!has(key)) {
    used_.insert(key);
    return fallback;
  }
  return required_choice(key, choices).value_or(fallback);
}

std::optional<std::vector<double>> ObjectReader::numbers(const std::string& key, size_t n, Range r) {
  const Json* v = take(key);
  if (!v) return std::nullopt;
  const std::string expect =
      (n ? "an array of " + std::to_string(n) + " numbers" : std::string("an array of numbers"));
  if (!v->is_array() || (n && v->size() != n)) {
    error(key, "expected " + expect + ", got " +
                   (v->is_array() ? "an array of " + std::to_string(v->size()) : type_name(*v)));
    return std::nullopt;
  }
  std::vector<double> out;
  for (size_t i = 0; i < v->size(); ++i) {
    auto x = to_number((*v)[i], pointer_of(key) + "/" + std::to_string(i), r);
    if (!x) return std::nullopt;
    out.push_back(*x);
  }
  return out;
}

std::optional<Vec3> ObjectReader::required_vec3(const std::string& key, Range range) {
  if (!has(key)) {
    used_.insert(key);
    if (object_) error(key, "missing; expected an array of 3 numbers");
    return std::nullopt;
  }
  auto v = numbers(key, 3, range);
  if (!v) return std::nullopt;
  return Vec3((*v)[0], (*v)[1], (*v)[2]);
}

Vec3 ObjectReader::vec3(const std::string& key, const Vec3& fallback, Range range) {
  if (!has(key)) {
    used_.insert(key);
    return fallback;
  }
  return required_vec3(key, range).value_or(fallback);
}

ObjectReader ObjectReader::object(const std::string& key) {
  return ObjectReader(take(key), pointer_of(key), diag_);
}

const Json* ObjectReader::array(const std::string& key) {
  const Json* v = take(key);
  if (v && !v->is_array()) {
    error(key, "expected an array, got " + type_name(*v));
    return nullptr;
  }
  return v;
}

void ObjectReader::finish() {
  if (!object_) return;
  std::vector<std::string> known(used_.begin(), used_.end());
  for (const auto& [key, value] : object_->items()) {
    if (used_.count(key)) continue;
    const std::string guess = suggest(key, known);
    error(key, guess.empty() ? "unknown key; expected one of " + quoted_list(known)
                             : "unknown key; did you mean \"" + guess + "\"?");
  }
}

Json parse_json_text(const std::string& text, const std::string& source) {
  try {
    return Json::parse(text);
  } catch (const Json::out_of_range& e) {
    // nlohmann reports numbers beyond double range without a position.
    std::string what = e.what();
    throw InputError(source + ": invalid JSON: " + shorten_json_error(what.substr(what.find(']') + 2)));
  } catch (const Json::parse_error& e) {
    // Translate the byte offset into line:column for a human.
    size_t line = 1, col = 1;
    for (size_t i = 0; i + 1 < e.byte && i < text.size(); ++i) {
      if (text[i] == '\n') ++line, col = 1;
      else ++col;
    }
    std::string what = e.what();
    const auto pos = what.find("syntax error");
    if (pos != std::string::npos) what = what.substr(pos);
    throw InputError(source + ":" + std::to_string(line) + ":" + std::to_string(col) +
                     ": invalid JSON: " + shorten_json_error(what));
  }
}

}  // namespace meniscus::pipeline
