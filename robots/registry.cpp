#include "robots/registry.hpp"

#include "robots/rvm1/rvm1.hpp"

namespace olp::robots {
namespace {

// Each model's code, one line each.
const ModelCode* const kRegistered[] = {
    &rvm1::modelCode(),
};

}  // namespace

const ModelCode* findModelCode(std::string_view ik) {
  for (const ModelCode* code : kRegistered)
    if (code->ik == ik) return code;
  return nullptr;
}

std::vector<std::string_view> registeredModelCodes() {
  std::vector<std::string_view> names;
  for (const ModelCode* code : kRegistered) names.push_back(code->ik);
  return names;
}

}  // namespace olp::robots
