#pragma once
// Whole-file output that never leaves a half-written file under the final name: the bytes go to
// PATH.partial, which is renamed to PATH once complete.

#include <string>
#include <string_view>

namespace wmsim {

// Writes `bytes` to `path` through `path`.partial. Throws std::runtime_error naming the file when
// it cannot be written or renamed; the .partial file is removed then.
void write_file_atomically(const std::string& path, std::string_view bytes);

}  // namespace wmsim
