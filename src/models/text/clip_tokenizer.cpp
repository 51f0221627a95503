// CLIP BPE tokenizer (transformers' slow CLIPTokenizer, BasicTokenizer path without ftfy).
#include "aniclipart/models/text/clip_tokenizer.h"

#include <ATen/ATen.h>

#include <algorithm>
#include <filesystem>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

#include "aniclipart/core/atomic_file.h"
#include "aniclipart/core/error.h"
#include "models/text/unicode.h"

namespace fs = std::filesystem;

namespace aniclipart::models {
namespace {

using unicode::kControl;
using unicode::kLetter;
using unicode::kNumber;
using unicode::kPySpace;
using unicode::kWhite;

// transformers caps the merges it reads at 49152 - 256 - 2 (the CLIP vocabulary size minus bytes and specials).
constexpr size_t kMaxMerges = 49152 - 256 - 2;

nlohmann::json read_json(const std::string& path) {
  try {
    return nlohmann::json::parse(core::read_file(path));
  } catch (const Error&) {
    throw;
  } catch (const std::exception& e) {
    throw input_error(path, str_cat("not valid JSON: ", e.what()));
  }
}

// A special token entry is a string or {"content": ...}.
std::string token_content(const nlohmann::json& v) {
  if (v.is_string()) return v.get<std::string>();
  if (v.is_object() && v.contains("content") && v["content"].is_string()) return v["content"].get<std::string>();
  return "";
}

// GPT-2 bytes_to_unicode: printable bytes map to themselves, the rest to 256, 257, ... in byte order.
std::vector<std::string> byte_unicode_table() {
  std::vector<std::string> table(256);
  int extra = 0;
  for (int b = 0; b < 256; ++b) {
    const bool printable = (b >= 33 && b <= 126) || (b >= 161 && b <= 172) || (b >= 174 && b <= 255);
    std::string s;
    unicode::append_utf8(s, printable ? b : 256 + extra++);
    table[b] = s;
  }
  return table;
}

bool is_letter(char32_t c) { return unicode::flags(c) & kLetter; }
bool is_number(char32_t c) { return unicode::flags(c) & kNumber; }

// BasicTokenizer(strip_accents=False, do_split_on_punc=False).tokenize(text), joined with single spaces.
std::vector<char32_t> basic_clean(const std::string& text) {
  std::vector<char32_t> cleaned;
  for (char32_t cp : unicode::decode_utf8(text)) {
    const uint8_t f = unicode::flags(cp);
    if (cp == 0 || cp == 0xFFFD || (f & kControl)) continue;
    if (f & kWhite) {
      cleaned.push_back(' ');
    } else if (unicode::is_cjk(cp)) {
      cleaned.push_back(' ');
      cleaned.push_back(cp);
      cleaned.push_back(' ');
    } else {
      cleaned.push_back(cp);
    }
  }
  const std::vector<char32_t> normal = unicode::nfc(cleaned);
  // whitespace_tokenize (str.split()), lower-case each token, join with " ".
  std::vector<char32_t> out, word;
  auto flush = [&] {
    if (word.empty()) return;
    if (!out.empty()) out.push_back(' ');
    for (char32_t c : unicode::lower(word)) out.push_back(c);
    word.clear();
  };
  for (char32_t cp : normal) {
    if (unicode::flags(cp) & kPySpace)
      flush();
    else
      word.push_back(cp);
  }
  flush();
  return out;
}

bool starts_with_ascii(const std::vector<char32_t>& s, size_t i, const char* lit) {
  for (size_t k = 0; lit[k]; ++k)
    if (i + k >= s.size() || s[i + k] != static_cast<char32_t>(lit[k])) return false;
  return true;
}

// re.findall of <\|startoftext\|>|<\|endoftext\|>|'s|'t|'re|'ve|'m|'ll|'d|[\p{L}]+|[\p{N}]|[^\s\p{L}\p{N}]+
// (IGNORECASE; the text is already lower case and its only whitespace is ' ').
std::vector<std::string> clip_pre_split(const std::vector<char32_t>& s) {
  static const char* const kLiterals[] = {"<|startoftext|>", "<|endoftext|>", "'s", "'t", "'re", "'ve", "'m", "'ll", "'d"};
  std::vector<std::string> pieces;
  size_t i = 0;
  while (i < s.size()) {
    size_t len = 0;
    for (const char* lit : kLiterals)
      if (starts_with_ascii(s, i, lit)) {
        len = std::char_traits<char>::length(lit);
        break;
      }
    if (!len) {
      const char32_t c = s[i];
      if (is_letter(c)) {
        while (i + len < s.size() && is_letter(s[i + len])) ++len;
      } else if (is_number(c)) {
        len = 1;
      } else if (!(unicode::flags(c) & kPySpace) && c != ' ') {
        while (i + len < s.size()) {
          const char32_t d = s[i + len];
          if (d == ' ' || (unicode::flags(d) & kPySpace) || is_letter(d) || is_number(d)) break;
          ++len;
        }
      }
    }
    if (!len) {
      ++i;  // whitespace: no match here
      continue;
    }
    pieces.push_back(unicode::encode_utf8(std::vector<char32_t>(s.begin() + i, s.begin() + i + len)));
    i += len;
  }
  return pieces;
}

}  // namespace

CLIPTokenizer CLIPTokenizer::load(const std::string& dir) {
  CLIPTokenizer t;
  t.byte_unicode_ = byte_unicode_table();
  const std::string vocab_path = (fs::path(dir) / "vocab.json").string();
  const std::string merges_path = (fs::path(dir) / "merges.txt").string();
  const nlohmann::json vocab = read_json(vocab_path);
  if (!vocab.is_object()) throw input_error(vocab_path, "vocab.json must be a JSON object token → id");
  for (auto it = vocab.begin(); it != vocab.end(); ++it) {
    if (!it.value().is_number_integer()) throw input_error(vocab_path, "id of token '" + it.key() + "' is not an integer");
    t.vocab_[it.key()] = it.value().get<int64_t>();
  }
  std::istringstream merges(core::read_file(merges_path));
  std::string line;
  size_t lineno = 0;
  while (std::getline(merges, line)) {
    ++lineno;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (lineno == 1 && line.rfind("#version", 0) == 0) continue;
    if (line.empty()) continue;
    if (t.merge_rank_.size() >= kMaxMerges) break;
    const auto sp = line.find(' ');
    if (sp == std::string::npos || sp == 0 || sp + 1 >= line.size() || line.find(' ', sp + 1) != std::string::npos)
      throw input_error(merges_path, str_cat("line ", lineno, ": a merge must be two symbols separated by one space"));
    t.merge_rank_.emplace(line, static_cast<int>(t.merge_rank_.size()));
  }
  if (t.merge_rank_.empty()) throw input_error(merges_path, "no merges");

  // Special tokens: tokenizer_config.json, then special_tokens_map.json overrides (transformers' precedence).
  std::string bos = "<|startoftext|>", eos = "<|endoftext|>", unk = "<|endoftext|>", pad = "<|endoftext|>";
  std::vector<std::string> added;
  for (const char* name : {"tokenizer_config.json", "special_tokens_map.json"}) {
    const fs::path p = fs::path(dir) / name;
    std::error_code ec;
    if (!fs::is_regular_file(p, ec)) continue;
    const nlohmann::json j = read_json(p.string());
    if (!j.is_object()) throw input_error(p.string(), "must be a JSON object");
    auto take = [&](const char* key, std::string& dst) {
      if (j.contains(key) && !token_content(j[key]).empty()) dst = token_content(j[key]);
    };
    take("bos_token", bos);
    take("eos_token", eos);
    take("unk_token", unk);
    take("pad_token", pad);
    if (j.contains("model_max_length") && j["model_max_length"].is_number_integer()) {
      const int64_t m = j["model_max_length"].get<int64_t>();
      if (m > 2 && m < 100000) t.model_max_length_ = m;
    }
    if (j.contains("added_tokens_decoder") && j["added_tokens_decoder"].is_object())
      for (const auto& v : j["added_tokens_decoder"]) added.push_back(token_content(v));
  }
  std::vector<std::string> problems;
  auto id_of = [&](const std::string& tok, const char* role) -> int64_t {
    auto it = t.vocab_.find(tok);
    if (it == t.vocab_.end()) {
      problems.push_back(str_cat(role, " \"", tok, "\" is not in vocab.json"));
      return -1;
    }
    return it->second;
  };
  t.bos_id_ = id_of(bos, "bos_token");
  t.eos_id_ = id_of(eos, "eos_token");
  t.unk_id_ = id_of(unk, "unk_token");
  t.pad_id_ = id_of(pad, "pad_token");
  if (!problems.empty()) {
    std::string msg = "bad tokenizer:";
    for (const auto& p : problems) msg += "\n  " + p;
    throw input_error(dir, msg);
  }
  for (const std::string& s : {bos, eos, unk, pad}) added.push_back(s);
  for (const std::string& s : added)
    if (!s.empty() && t.vocab_.count(s) && std::find(t.specials_.begin(), t.specials_.end(), s) == t.specials_.end())
      t.specials_.push_back(s);
  std::stable_sort(t.specials_.begin(), t.specials_.end(),
                   [](const std::string& a, const std::string& b) { return a.size() > b.size(); });
  return t;
}

std::vector<std::string> CLIPTokenizer::bpe(const std::string& word) const {
  // word: UTF-8 of byte-unicode symbols; each code point is one initial symbol, the last gets "</w>".
  std::vector<std::string> sym;
  for (char32_t cp : unicode::decode_utf8(word)) {
    std::string s;
    unicode::append_utf8(s, cp);
    sym.push_back(s);
  }
  if (sym.empty()) return sym;
  sym.back() += "</w>";
  while (sym.size() > 1) {
    int best = std::numeric_limits<int>::max();
    size_t best_i = 0;
    for (size_t i = 0; i + 1 < sym.size(); ++i) {
      auto it = merge_rank_.find(sym[i] + " " + sym[i + 1]);
      if (it != merge_rank_.end() && it->second < best) {
        best = it->second;
        best_i = i;
      }
    }
    if (best == std::numeric_limits<int>::max()) break;
    const std::string first = sym[best_i], second = sym[best_i + 1];
    std::vector<std::string> merged;
    for (size_t i = 0; i < sym.size();) {
      if (i + 1 < sym.size() && sym[i] == first && sym[i + 1] == second) {
        merged.push_back(first + second);
        i += 2;
      } else {
        merged.push_back(sym[i]);
        ++i;
      }
    }
    sym.swap(merged);
  }
  return sym;
}

std::vector<std::string> CLIPTokenizer::tokenize_plain(const std::string& text) const {
  std::vector<std::string> out;
  for (const std::string& piece : clip_pre_split(basic_clean(text))) {
    std::string mapped;
    for (unsigned char b : piece) mapped += byte_unicode_[b];
    for (auto& s : bpe(mapped)) out.push_back(std::move(s));
  }
  return out;
}

std::vector<std::string> CLIPTokenizer::tokenize(const std::string& text) const {
  // Split out special tokens first (transformers' added-token trie: leftmost, longest match).
  std::vector<std::string> out;
  size_t start = 0, i = 0;
  while (i < text.size()) {
    const std::string* hit = nullptr;
    for (const auto& sp : specials_)
      if (text.compare(i, sp.size(), sp) == 0) {
        hit = &sp;
        break;
      }
    if (!hit) {
      ++i;
      continue;
    }
    for (auto& s : tokenize_plain(text.substr(start, i - start))) out.push_back(std::move(s));
    out.push_back(*hit);
    i += hit->size();
    start = i;
  }
  for (auto& s : tokenize_plain(text.substr(start))) out.push_back(std::move(s));
  return out;
}

std::vector<int64_t> CLIPTokenizer::encode(const std::string& text) const {
  std::vector<int64_t> ids;
  for (const auto& tok : tokenize(text)) {
    auto it = vocab_.find(tok);
    ids.push_back(it == vocab_.end() ? unk_id_ : it->second);
  }
  return ids;
}

TokenBatch CLIPTokenizer::encode_batch(const std::vector<std::string>& prompts, int64_t max_length,
                                       bool pad_to_longest) const {
  if (max_length <= 0) max_length = model_max_length_;
  ANICLIPART_CHECK(max_length >= 2, "max_length must be at least 2 (bos + eos), got ", max_length);
  std::vector<std::vector<int64_t>> rows;
  int64_t longest = 0;
  for (const auto& p : prompts) {
    std::vector<int64_t> ids = encode(p);
    if (static_cast<int64_t>(ids.size()) > max_length - 2) ids.resize(max_length - 2);
    ids.insert(ids.begin(), bos_id_);
    ids.push_back(eos_id_);
    longest = std::max<int64_t>(longest, ids.size());
    rows.push_back(std::move(ids));
  }
  const int64_t L = pad_to_longest ? longest : max_length;
  TokenBatch b;
  b.input_ids = at::full({static_cast<int64_t>(rows.size()), L}, pad_id_, at::kLong);
  b.attention_mask = at::zeros({static_cast<int64_t>(rows.size()), L}, at::kLong);
  auto ids = b.input_ids.accessor<int64_t, 2>();
  auto mask = b.attention_mask.accessor<int64_t, 2>();
  for (size_t r = 0; r < rows.size(); ++r)
    for (size_t c = 0; c < rows[r].size(); ++c) {
      ids[r][c] = rows[r][c];
      mask[r][c] = 1;
    }
  return b;
}

}  // namespace aniclipart::models
