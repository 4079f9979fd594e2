#pragma once
/// \file
/// Whole-file reading and writing. Every output a later command reads is written whole or not at
/// all: to a temporary name beside it, flushed, then renamed into place.

#include <string>

namespace helisim::common {

/// The whole file. Throws InputError "path: cannot open the <what>" if it cannot be read.
std::string ReadWholeFile(const std::string& path, const std::string& what = "file");

/// Writes `text` to `path` atomically (temporary file, then rename). Throws OutputError naming the
/// file.
void WriteFileAtomic(const std::string& path, const std::string& text);

}  // namespace helisim::common
