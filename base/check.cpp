// Out-of-line failure path of MENISCUS_CHECK, so the macro stays small at every call site.
#include "base/check.hpp"

namespace meniscus {

void fail_check(const char* file, int line, const char* cond, const std::string& msg) {
  throw InvariantError(std::string(file) + ":" + std::to_string(line) + ": check failed (" +
                       cond + "): " + msg);
}

}  // namespace meniscus
