#pragma once
// What every reader of TOML text shares: the input-file loader and its --set values
// (config.cpp) and the sweep file (sweep/sweep_file.cpp), so that both reject the same text
// with the same one-line messages.
#include <cstddef>
#include <string>
#include <string_view>

#include <toml.hpp>

namespace onion::input_text {

// Every message goes through here, so that it is one line whatever the user typed.
[[noreturn]] void fail(std::string message);

// `text` without the spaces and tabs at either end.
std::string trim(std::string_view text);

// `text` cut to at most `max` bytes at a character boundary, with " ..." if cut: what a message
// quotes of the user's text, so that its one line stays readable whatever was written.
std::string excerpt(std::string_view text, std::size_t max = 80);

// TOML text must be UTF-8, and toml11 3.7 reads past the end of its buffer on some invalid
// sequences inside strings (found by fuzz/fuzz_input_file), so text is checked with this
// before toml11 sees it. The 1-based line of the first byte that does not belong to valid
// UTF-8; 0 if there is none.
std::size_t first_invalid_utf8_line(std::string_view text);

// toml11 parses nested arrays and inline tables by recursion, so that some ten thousand
// levels overflow the stack before it can complain: the text is checked with this first. The
// 1-based line where brackets and braces outside strings and comments first nest deeper than
// max_nesting; 0 if they never do.
inline constexpr std::size_t max_nesting = 100;
std::size_t first_too_deep_line(std::string_view text);
// Fails with "`where`: nested too deeply (...)" if `text` nests too deeply.
void check_nesting(std::string_view text, const std::string& where);

// toml11 looks for the end of a value's line at every value, so a long line costs it the
// square of its length: longer lines are refused.
inline constexpr std::size_t max_line_length = 16384;

// The TOML document `text` of the file `name`. Fails with "name:line: not valid UTF-8 ..." or
// "name:line: nested too deeply ...", "name:line: a line of N characters ..." or
// "name:line: TOML syntax error: ...".
toml::value parse_document(const std::string& text, const std::string& name);

}  // namespace onion::input_text
