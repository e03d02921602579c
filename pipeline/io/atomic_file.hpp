// Writing an output file so that nothing good is ever lost: the bytes go to a
// temporary file beside the target (same folder, same extension, so format
// detection by extension still works) and are renamed over it only when
// complete. An interrupted run leaves the old file, never a half-written one.
#pragma once

#include <functional>
#include <span>
#include <string>

namespace pipeline {

// Calls write(temporary_path), then renames it to `path`; on any exception
// the temporary is removed and the exception propagates.
void writeAtomically(const std::string& path, const std::function<void(const std::string&)>& write);

void writeFileAtomically(const std::string& path, std::span<const char> bytes);

}  // namespace pipeline
