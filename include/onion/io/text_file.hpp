#pragma once
#include <filesystem>
#include <string>

namespace onion {

// Writes `text` to `path` such that `path` is at any moment either absent, the old file or
// the complete new one: the text goes to `path`.tmp, is synced to disk and renamed over
// `path`. Throws std::runtime_error naming the file.
void write_text_atomic(const std::filesystem::path& path, const std::string& text);

}  // namespace onion
