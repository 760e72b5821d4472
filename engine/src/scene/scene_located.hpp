// scene_located.hpp (internal): where a scene key was written, and errors and warnings
// located there (FILE:LINE:COLUMN: FIELD: what), shared by the scene's readers and
// compilers.
#pragma once

#include <string>

#include "hapto/core/errors.hpp"
#include "hapto/core/yaml_reader.hpp"
#include "hapto/engine/scene/scene_model.hpp"

namespace hapto::engine::detail {

// where key (or the map itself, when key is empty or absent) was written
inline SourceLocation where(const MapReader& m, const std::string& key) {
  SourceLocation at{m.file(), 0, 0, key.empty() ? m.path() : m.path() + "." + key};
  m.locate(key, at.line, at.column);
  return at;
}

inline InputError located(const SourceLocation& at, const std::string& what) {
  return InputError(at.file, at.line, at.column, at.field, what);
}

// a warning reads like an error: FILE:LINE:COLUMN: FIELD: what
inline void warn(SceneModel& model, const SourceLocation& at, const std::string& what) {
  model.warnings.push_back(located(at, what).what());
}

}  // namespace hapto::engine::detail
