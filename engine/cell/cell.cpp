#include "engine/cell/cell.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>

#include "engine/core/text.hpp"

namespace olp {

std::string objectNameProblem(const std::string& name) {
  const bool word = !name.empty() && std::all_of(name.begin(), name.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-';
  });
  if (!word) return fmt::format("name '{}' may hold only letters, digits, '_' and '-'", clipped(name));
  if (name == "floor") return "the name 'floor' is the floor plane's";
  return "";
}

bool validObjectName(const std::string& name) { return objectNameProblem(name).empty(); }

const Object* Cell::findObject(const std::string& name) const {
  for (const Object& o : objects)
    if (o.name == name) return &o;
  return nullptr;
}

const Device* Cell::findDevice(const std::string& name) const {
  for (const Device& d : devices)
    if (d.name == name) return &d;
  return nullptr;
}

}  // namespace olp
