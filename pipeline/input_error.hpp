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
  void error(const std::string& where, const std::string& what) {
    errors_.push_back(source_ + ": " + where + ": " + what);
  }
  bool empty() const { return errors_.empty(); }
  /// Throws InputError with everything collected so far, if anything was.
  void throw_if_any() const {
    if (!errors_.empty()) throw InputError(errors_);
  }
  const std::string& source() const { return source_; }

 private:
  std::string source_;
  std::vector<std::string> errors_;
};

}  // namespace meniscus::pipeline
