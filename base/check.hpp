// Invariant checks (error channel 2 of DESIGN.md): always-on MENISCUS_CHECK and debug-only
// MENISCUS_DCHECK. A failed check is a bug in meniscus, never bad user input.
#pragma once

#include <stdexcept>
#include <string>

namespace meniscus {

/// Thrown when an internal invariant does not hold; the CLI maps it to exit code 1.
class InvariantError : public std::logic_error {
 public:
  using std::logic_error::logic_error;
};

[[noreturn]] void fail_check(const char* file, int line, const char* cond, const std::string& msg);

}  // namespace meniscus

#define MENISCUS_CHECK(cond, msg)                                      \
  do {                                                                 \
    if (!(cond)) ::meniscus::fail_check(__FILE__, __LINE__, #cond, (msg)); \
  } while (0)

#ifdef NDEBUG
// Not evaluated, but still compiled, so its variables count as used.
#define MENISCUS_DCHECK(cond, msg) \
  do {                             \
    if (false) {                   \
      (void)(cond);                \
      (void)(msg);                 \
    }                              \
  } while (0)
#else
#define MENISCUS_DCHECK(cond, msg) MENISCUS_CHECK(cond, msg)
#endif
