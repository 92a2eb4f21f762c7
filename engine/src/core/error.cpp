#include "granular/error.hpp"

#include <fmt/format.h>

namespace granular {

// One problem a line, in the order found.
Error::Error(ErrorKind kind, const std::vector<std::string>& problems)
    : std::runtime_error(fmt::format("{}", fmt::join(problems, "\n"))), kind_(kind) {}

std::string value_text(double v) { return fmt::format("{:.6g}", v); }

}  // namespace granular
