// Internal Unicode helpers for the CLIP tokenizer (tables generated from Python's unicodedata).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace aniclipart::models::unicode {

enum Flag : uint8_t {
  kLetter = 1,    // general category L*
  kNumber = 2,    // N*
  kWhite = 4,     // transformers _is_whitespace: " \t\n\r" or Zs
  kControl = 8,   // transformers _is_control: C* except \t \n \r
  kPySpace = 16,  // Python str.isspace()
};

/// UTF-8 → code points; invalid sequences become U+FFFD.
std::vector<char32_t> decode_utf8(const std::string& s);
/// Code points → UTF-8.
std::string encode_utf8(const std::vector<char32_t>& cps);
void append_utf8(std::string& out, char32_t cp);
/// Flag bits of a code point.
uint8_t flags(char32_t cp);
/// transformers' _is_chinese_char (CJK ideograph blocks).
bool is_cjk(char32_t cp);
/// Python str.lower() of a whole string (with the Final_Sigma rule).
std::vector<char32_t> lower(const std::vector<char32_t>& s);
/// unicodedata.normalize("NFC", s).
std::vector<char32_t> nfc(const std::vector<char32_t>& s);

}  // namespace aniclipart::models::unicode
