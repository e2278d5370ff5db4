// Error channel 1 of DESIGN.md: bad user input. Each message is one line that says where
// (file, JSON pointer or file:line) and what was expected. The CLI prints them and exits 2.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

namespace meniscus::pipeline {

class InputError : public std::runtime_error {
 public:
  explicit InputError(std::vector<std::string> messages)
      : std::runtime_error(join(messages)), messages_(std::move(messages)) {}
  explicit InputError(const std::string& message) : InputError(std::vector<std::string>{message}) {}
  const std::vector<std::string>& messages() const { return messages_; }

 private:
  static std::string join(const std::vector<std::string>& m) {
    std::string s;
    for (const auto& line : m) s += (s.empty() ? "" : "\n") + line;
    return s;
  }
  std::vector<std::string> messages_;
};

/// Collects located input errors so that a user sees all of them at once, not just the first.
class Diagnostics {
 public:
  explicit Diagnostics(std::string source) : source_(std::move(source)) {}
  /// Past kMaxErrors lines, errors are only counted: a file with a thousand bad entries gets
  /// the first few and one line saying how many more (the last line of the InputError).
  void error(const std::string& where, const std::string& what) {
    if (errors_.size() < kMaxErrors) {
      errors_.push_back(source_ + ": " + where + ": " + what);
    } else {
      ++more_;
    }
  }
  bool empty() const { return errors_.empty(); }
  /// Throws InputError with everything collected so far, if anything was.
  void throw_if_any() const {
    if (errors_.empty()) return;
    std::vector<std::string> lines = errors_;
    if (more_) lines.push_back(source_ + ": " + std::to_string(more_) + " more errors not shown");
    throw InputError(lines);
  }
  const std::string& source() const { return source_; }

 private:
  static constexpr size_t kMaxErrors = 12;
  std::string source_;
  std::vector<std::string> errors_;
  size_t more_ = 0;
};

}  // namespace meniscus::pipeline
