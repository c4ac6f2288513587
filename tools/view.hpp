#pragma once
// The 3D view's scene document for `vet --html` and `path --html` (view.cpp).

#include <nlohmann/json.hpp>
#include <string>

#include "engine/cell/cell.hpp"
#include "engine/path/program.hpp"
#include "engine/vet/trace.hpp"

namespace olp::cli {

/// Of a vet run: its findings and clearance curve, the released parts where physics settled
/// them.
nlohmann::json sceneFor(const Cell& cell, const vet::VetResult& vet, const std::string& cell_name,
                        const std::string& program_name);
/// Of the program's timed path alone.
nlohmann::json sceneFor(const Cell& cell, const Program& prog, const std::string& cell_name,
                        const std::string& program_name);

}  // namespace olp::cli
