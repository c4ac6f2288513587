#include "engine/cell/cell.hpp"

namespace olp {

const Object* Cell::findObject(const std::string& name) const {
  for (const Object& o : objects)
    if (o.name == name) return &o;
  return nullptr;
}

}  // namespace olp
