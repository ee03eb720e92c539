#include "input_text.hpp"

#include <algorithm>
#include <cstdint>
#include <sstream>

#include <fmt/format.h>

#include "onion/core/error.hpp"

namespace onion::input_text {
namespace {

// toml11 explains a syntax error over several lines, drawing the offending line with a marker
// and a note under it; keep its headline, the line number and the note.
std::string condense_toml_error(const std::string& file, const toml::exception& error) {
  std::istringstream lines(error.what());
  std::string headline;
  std::getline(lines, headline);
  for (const std::string_view prefix : {"[error] ", "toml::"}) {
    if (headline.starts_with(prefix)) headline.erase(0, prefix.size());
  }
  if (const auto colon = headline.find(": ");
      colon != std::string::npos && colon < headline.find(' '))
    headline.erase(0, colon + 2);  // the name of toml11's parsing function
  headline = trim(headline);
  while (headline.ends_with('.')) headline.pop_back();

  std::string note;
  for (std::string line; std::getline(lines, line);) {
    const auto bar = line.find('|');
    if (bar == std::string::npos || line.find_first_not_of(' ') != bar) continue;
    const std::string marked = trim(std::string_view(line).substr(bar + 1));
    if (marked.empty() || (marked[0] != '^' && marked[0] != '~')) continue;
    const auto text = marked.find_first_not_of("^~-");
    note = text == std::string::npos ? "" : trim(std::string_view(marked).substr(text));
  }
  while (note.ends_with('.')) note.pop_back();

  std::string message = headline.empty() ? note : headline;
  if (!headline.empty() && !note.empty() && note != "here") message += " (" + note + ")";
  const auto& where = error.location();
  const std::string at =
      where.file_name() == file ? fmt::format("{}:{}", file, where.line()) : file;
  return fmt::format("{}: TOML syntax error: {}", at, message);
}

}  // namespace

void fail(std::string message) {
  std::replace_if(
      message.begin(), message.end(), [](char c) { return c == '\n' || c == '\r'; }, ' ');
  throw InputError(message);
}

std::string trim(std::string_view text) {
  const auto begin = text.find_first_not_of(" \t");
  if (begin == std::string_view::npos) return "";
  const auto end = text.find_last_not_of(" \t");
  return std::string(text.substr(begin, end - begin + 1));
}

std::string excerpt(std::string_view text, std::size_t max) {
  if (text.size() <= max) return std::string(text);
  std::size_t cut = max;
  while (cut > 0 && (static_cast<unsigned char>(text[cut]) & 0xC0) == 0x80) --cut;
  return std::string(text.substr(0, cut)) + " ...";
}

std::size_t first_invalid_utf8_line(std::string_view text) {
  std::size_t line = 1;
  for (std::size_t i = 0; i < text.size();) {
    const auto lead = static_cast<unsigned char>(text[i]);
    if (lead < 0x80) {
      line += lead == '\n' ? 1 : 0;
      ++i;
      continue;
    }
    // Lead byte: the number of continuation bytes and the smallest code point of that length
    // (anything smaller is an overlong form).
    const std::size_t extra = lead >= 0xF0 ? 3 : lead >= 0xE0 ? 2 : lead >= 0xC0 ? 1 : 0;
    const std::uint32_t smallest = extra == 3 ? 0x10000 : extra == 2 ? 0x800 : 0x80;
    if (extra == 0 || lead >= 0xF8 || i + extra >= text.size()) return line;
    std::uint32_t code = lead & (0x3Fu >> extra);
    for (std::size_t k = 1; k <= extra; ++k) {
      const auto next = static_cast<unsigned char>(text[i + k]);
      if ((next & 0xC0) != 0x80) return line;
      code = (code << 6) | (next & 0x3Fu);
    }
    // UTF-16 surrogates and values beyond Unicode are not UTF-8 either.
    if (code < smallest || (code >= 0xD800 && code <= 0xDFFF) || code > 0x10FFFF) return line;
    i += extra + 1;
  }
  return 0;
}

std::size_t first_too_deep_line(std::string_view text) {
  std::size_t line = 1, depth = 0;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '\n') {
      ++line;
    } else if (c == '#') {
      while (i + 1 < text.size() && text[i + 1] != '\n') ++i;
    } else if (c == '"' || c == '\'') {
      // A string, basic or literal, one-line or multi-line: skipped to its closing quotes.
      const std::size_t quotes = text.substr(i, 3) == std::string(3, c) ? 3 : 1;
      const std::string_view close = text.substr(i, quotes);
      for (i += quotes; i < text.size() && text.substr(i, quotes) != close; ++i) {
        if (text[i] == '\n') ++line;
        if (c == '"' && text[i] == '\\') ++i;  // an escape: the next character is not a quote
      }
      i += quotes - 1;
    } else if (c == '[' || c == '{') {
      if (++depth > max_nesting) return line;
    } else if ((c == ']' || c == '}') && depth > 0) {
      --depth;
    }
  }
  return 0;
}

void check_nesting(std::string_view text, const std::string& where) {
  if (first_too_deep_line(text) > 0)
    fail(fmt::format("{}: nested too deeply (more than {} levels of arrays and inline tables)",
                     where, max_nesting));
}

toml::value parse_document(const std::string& text, const std::string& name) {
  if (const std::size_t line = first_invalid_utf8_line(text); line > 0)
    fail(fmt::format("{}:{}: not valid UTF-8 (a TOML file must be UTF-8)", name, line));
  std::size_t line_number = 1;
  for (std::size_t begin = 0; begin < text.size(); ++line_number) {
    const std::size_t end = std::min(text.find('\n', begin), text.size());
    if (end - begin > max_line_length)
      fail(fmt::format("{}:{}: a line of {} characters, longer than an input line may be ({})",
                       name, line_number, end - begin, max_line_length));
    begin = end + 1;
  }
  if (const std::size_t line = first_too_deep_line(text); line > 0)
    check_nesting(text, fmt::format("{}:{}", name, line));
  std::istringstream parsed(text);
  try {
    return toml::parse(parsed, name);
  } catch (const toml::exception& error) {
    fail(condense_toml_error(name, error));
  }
}

}  // namespace onion::input_text
