// output_files.hpp: files written whole or not at all.
#pragma once

#include <string>

namespace hapto {

// writes text to path through a temporary file of its own (PATH.XXXXXX) and a rename, so
// a failure never leaves a half-written file nor touches another, and a reader that sees
// the file sees all of it; std::runtime_error naming the path
void write_file_atomic(const std::string& path, const std::string& text);

}  // namespace hapto
