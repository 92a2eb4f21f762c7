#include "granular/error.hpp"

namespace granular {
namespace {
std::string join(const std::vector<std::string>& problems) {
  std::string out;
  for (const auto& p : problems) {
    if (!out.empty()) out += '\n';
    out += p;
  }
  return out;
}
}  // namespace

Error::Error(ErrorKind kind, const std::vector<std::string>& problems)
    : std::runtime_error(join(problems)), kind_(kind) {}

}  // namespace granular
