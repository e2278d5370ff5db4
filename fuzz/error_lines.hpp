// The rule both fuzz targets enforce on a rejected input (issue 18): a few error lines, each a
// single line under 200 characters as the CLI prints it. A broken rule aborts, so libFuzzer keeps it as a finding.
#pragma once

#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

namespace meniscus::fuzz {

constexpr size_t kMaxLines = 20;
// The CLI prints each message after "error: ", and the whole line must stay under 200.
constexpr size_t kMaxLineLength = 199 - 7;

inline void check_error_lines(const std::vector<std::string>& lines) {
  const auto fail = [](const char* what, const std::string& line) {
    std::fprintf(stderr, "error-line rule broken: %s: %.300s\n", what, line.c_str());
    std::abort();
  };
  if (lines.empty()) fail("an InputError without a message", "");
  if (lines.size() > kMaxLines) fail("more than 20 lines", std::to_string(lines.size()) + " lines");
  for (const auto& line : lines) {
    if (line.size() > kMaxLineLength) fail("a line of 200 characters or more", line);
    if (line.find_first_of("\n\r") != std::string::npos) fail("a message of several lines", line);
  }
}

}  // namespace meniscus::fuzz
