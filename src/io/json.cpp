#include "onion/io/json.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <type_traits>
#include <utility>
#include <variant>

#include <fmt/format.h>
#include <unistd.h>

namespace onion {

struct JsonObject::Entry {
  std::string key;
  std::variant<double, long, bool, std::string, JsonObject, std::vector<double>> value;
};

namespace {

// The escapes JSON spells with two characters; nullptr for every other character.
const char* short_escape(char c) {
  switch (c) {
    case '"':
      return "\\\"";
    case '\\':
      return "\\\\";
    case '\b':
      return "\\b";
    case '\f':
      return "\\f";
    case '\n':
      return "\\n";
    case '\r':
      return "\\r";
    case '\t':
      return "\\t";
    default:
      return nullptr;
  }
}

void append_string(std::string& out, const std::string& text) {
  out += '"';
  for (const char c : text) {
    const auto byte = static_cast<unsigned char>(c);
    if (const char* escape = short_escape(c))
      out += escape;
    else if (byte < 0x20)  // the remaining control characters; UTF-8 bytes pass through
      out += fmt::format("\\u{:04x}", byte);
    else
      out += c;
  }
  out += '"';
}

// fmt's default for doubles is the shortest text that reads back to the same double.
void append_number(std::string& out, double value) {
  out += std::isfinite(value) ? fmt::format("{}", value) : "null";
}

void append_array(std::string& out, const std::vector<double>& values) {
  out += '[';
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (i > 0) out += ", ";
    append_number(out, values[i]);
  }
  out += ']';
}

// Removes the temporary file, which must not be left behind to be mistaken for output.
[[noreturn]] void fail_write(const std::filesystem::path& tmp, const std::filesystem::path& file,
                             int error) {
  std::remove(tmp.c_str());
  throw std::runtime_error(
      fmt::format("cannot write '{}': {}", file.string(), std::strerror(error)));
}

void new_line(std::string& out, int indent, int depth) {
  if (indent <= 0) return;
  out += '\n';
  out.append(static_cast<std::size_t>(indent) * static_cast<std::size_t>(depth), ' ');
}

}  // namespace

JsonObject::JsonObject() = default;
JsonObject::JsonObject(const JsonObject&) = default;
JsonObject::JsonObject(JsonObject&&) noexcept = default;
JsonObject& JsonObject::operator=(const JsonObject&) = default;
JsonObject& JsonObject::operator=(JsonObject&&) noexcept = default;
JsonObject::~JsonObject() = default;

JsonObject& JsonObject::set(const std::string& key, double value) {
  return set_entry({key, value});
}
JsonObject& JsonObject::set(const std::string& key, long value) {
  return set_entry({key, value});
}
JsonObject& JsonObject::set(const std::string& key, int value) {
  return set(key, long{value});
}
JsonObject& JsonObject::set(const std::string& key, bool value) {
  return set_entry({key, value});
}
JsonObject& JsonObject::set(const std::string& key, std::string value) {
  return set_entry({key, std::move(value)});
}
JsonObject& JsonObject::set(const std::string& key, const char* value) {
  return set(key, std::string(value));
}
JsonObject& JsonObject::set(const std::string& key, JsonObject value) {
  return set_entry({key, std::move(value)});
}
JsonObject& JsonObject::set(const std::string& key, std::vector<double> value) {
  return set_entry({key, std::move(value)});
}

JsonObject& JsonObject::set_entry(Entry entry) {
  const auto same_key = [&](const Entry& e) { return e.key == entry.key; };
  if (const auto it = std::find_if(entries_.begin(), entries_.end(), same_key);
      it != entries_.end())
    it->value = std::move(entry.value);
  else
    entries_.push_back(std::move(entry));
  return *this;
}

std::string JsonObject::dump(int indent) const {
  std::string out;
  dump_to(out, indent, 0);
  return out;
}

void JsonObject::dump_to(std::string& out, int indent, int depth) const {
  if (entries_.empty()) {
    out += "{}";
    return;
  }
  out += '{';
  for (std::size_t i = 0; i < entries_.size(); ++i) {
    if (i > 0) out += indent > 0 ? "," : ", ";
    new_line(out, indent, depth + 1);
    append_string(out, entries_[i].key);
    out += ": ";
    std::visit(
        [&](const auto& value) {
          using T = std::decay_t<decltype(value)>;
          if constexpr (std::is_same_v<T, double>)
            append_number(out, value);
          else if constexpr (std::is_same_v<T, long>)
            out += fmt::format("{}", value);
          else if constexpr (std::is_same_v<T, bool>)
            out += value ? "true" : "false";
          else if constexpr (std::is_same_v<T, std::string>)
            append_string(out, value);
          else if constexpr (std::is_same_v<T, JsonObject>)
            value.dump_to(out, indent, depth + 1);
          else
            append_array(out, value);
        },
        entries_[i].value);
  }
  new_line(out, indent, depth);
  out += '}';
}

void write_text_atomic(const std::filesystem::path& path, const std::string& text) {
  std::filesystem::path tmp = path;
  tmp += ".tmp";
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (f == nullptr) fail_write(tmp, tmp, errno);
  // fsync before the rename: otherwise a crash soon after could leave the new name pointing
  // at data that never reached the disk.
  const bool written = std::fwrite(text.data(), 1, text.size(), f) == text.size() &&
                       std::fflush(f) == 0 && fsync(fileno(f)) == 0;
  const int write_error = errno;
  const bool closed = std::fclose(f) == 0;
  if (!written) fail_write(tmp, tmp, write_error);
  if (!closed) fail_write(tmp, tmp, errno);
  if (std::rename(tmp.c_str(), path.c_str()) != 0) fail_write(tmp, path, errno);
}

}  // namespace onion
