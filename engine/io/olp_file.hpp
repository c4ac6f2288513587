#pragma once
// The workcell status file `.olp` of docs/formats.md: cameras, lights, materials, the robots and
// where they stand, the objects with their geometry, poses, names and physics, the floor and
// the vetting settings.

#include <functional>
#include <string>
#include <string_view>

#include "engine/cell/cell.hpp"
#include "engine/robot/robot_model.hpp"

namespace olp {

/// Gives the model that a `ROBOT MODELS` record names; `cell_dir` is the cell file's folder,
/// where a model's `.robot` file is looked up first. Throws InputError when there is none.
using ModelLoader = std::function<RobotModel(const std::string& name, const std::string& cell_dir)>;

/// Parses a `.olp` file's text. `display_name` is the file name messages use, `base_dir` the
/// folder that mesh paths are relative to. Every mesh file named is read to check that it and
/// its part exist; `ROBOT GEOMETRY` gives link k the file's part k, in the link's frame.
/// Sections may come in any order. Throws InputError with file and line.
Cell parseCell(std::string_view text, const std::string& display_name, const std::string& base_dir,
               const ModelLoader& load_model);
/// Reads and parses a `.olp` file; paths in it are relative to its folder.
Cell loadCell(const std::string& path, const ModelLoader& load_model);

/// The `.olp` text of a cell, in the section order of docs/formats.md, with mesh paths relative to
/// `cell.base_dir`; parseCell reads it back to the same cell.
/// Throws std::invalid_argument for a cell no file can hold (a name or path with white space).
std::string writeCell(const Cell& cell);

}  // namespace olp
