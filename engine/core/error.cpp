#include "engine/core/error.hpp"

#include <fmt/format.h>

namespace olp {
namespace {
std::string compose(const std::string& file, int line, const std::string& message) {
  if (file.empty()) return message;
  if (line <= 0) return fmt::format("{}: {}", file, message);
  return fmt::format("{}:{}: {}", file, line, message);
}
}  // namespace

InputError::InputError(std::string message)
    : std::runtime_error(message), message_(std::move(message)) {}

InputError::InputError(std::string file, int line, std::string message)
    : std::runtime_error(compose(file, line, message)),
      file_(std::move(file)),
      line_(line),
      message_(std::move(message)) {}

}  // namespace olp
