#pragma once
#include <filesystem>
#include <string>
#include <vector>

namespace onion {

// A JSON object that keeps its keys in insertion order, enough to write summary.json.
// Doubles are written in the shortest form that reads back to the same value; NaN and
// infinities, which JSON cannot represent, are written as null.
class JsonObject {
 public:
  JsonObject();
  JsonObject(const JsonObject&);
  JsonObject(JsonObject&&) noexcept;
  JsonObject& operator=(const JsonObject&);
  JsonObject& operator=(JsonObject&&) noexcept;
  ~JsonObject();

  // Setting a key that exists replaces its value in place, keeping its position.
  JsonObject& set(const std::string& key, double value);
  JsonObject& set(const std::string& key, long value);
  JsonObject& set(const std::string& key, int value);
  JsonObject& set(const std::string& key, bool value);
  JsonObject& set(const std::string& key, std::string value);
  JsonObject& set(const std::string& key, const char* value);  // else a literal would pick bool
  JsonObject& set(const std::string& key, JsonObject value);
  JsonObject& set(const std::string& key, std::vector<double> value);

  // Nested objects one key a line, indented by `indent` spaces a level; arrays on one line.
  // indent <= 0 puts everything on one line.
  [[nodiscard]] std::string dump(int indent = 2) const;

 private:
  struct Entry;
  std::vector<Entry> entries_;

  JsonObject& set_entry(Entry entry);
  void dump_to(std::string& out, int indent, int depth) const;
};

// Writes `text` to `path` such that `path` is at any moment either absent, the old file or
// the complete new one: the text goes to `path`.tmp, is synced to disk and renamed over
// `path`. Throws std::runtime_error naming the file.
void write_text_atomic(const std::filesystem::path& path, const std::string& text);

}  // namespace onion
