#include "aniclipart/batch/job_file.h"

#include <filesystem>
#include <fstream>
#include <algorithm>
#include <set>
#include <sstream>

#include "aniclipart/core/error.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace aniclipart::batch {

namespace {

bool valid_id(const std::string& id) {
  if (id.empty() || id.size() > 100 || id == "." || id == "..") return false;
  for (char c : id)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '_' || c == '-')) return false;
  return true;
}

// One CSV record from `in` (RFC 4180: quoted fields, doubled quotes, newlines inside quotes).
bool read_csv_record(std::istream& in, std::vector<std::string>& fields, int& line) {
  fields.clear();
  std::string field;
  bool quoted = false, any = false;
  char c;
  while (in.get(c)) {
    any = true;
    if (quoted) {
      if (c == '"') {
        if (in.peek() == '"') field += static_cast<char>(in.get());
        else quoted = false;
      } else {
        if (c == '\n') ++line;
        field += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      fields.push_back(field);
      field.clear();
    } else if (c == '\n') {
      ++line;
      fields.push_back(field);
      return true;
    } else if (c != '\r') {
      field += c;
    }
  }
  if (!any) return false;
  fields.push_back(field);
  return true;
}

// A CSV cell as JSON: true/false, numbers, else the text.
json csv_value(const std::string& s) {
  if (s == "true") return true;
  if (s == "false") return false;
  if (!s.empty()) {
    json j = json::parse(s, nullptr, false);
    if (!j.is_discarded() && j.is_number()) return j;
  }
  return s;
}

}  // namespace

std::vector<std::string> option_args(const std::string& key, const json& v) {
  const std::string flag = "--" + key;
  if (v.is_null() || (v.is_boolean() && !v.get<bool>())) return {};
  if (v.is_boolean()) return {flag};
  if (v.is_string()) return {flag, v.get<std::string>()};
  if (v.is_number()) return {flag, v.dump()};
  if (v.is_array()) {
    std::string joined;
    for (const auto& e : v) {
      if (!(e.is_string() || e.is_number())) throw input_error(key, "a list may hold only strings and numbers");
      joined += (joined.empty() ? "" : ",") + (e.is_string() ? e.get<std::string>() : e.dump());
    }
    return {flag, joined};
  }
  throw input_error(key, "an option's value must be a string, a number, true/false or a list, not " + v.dump());
}

std::vector<JobItem> read_job_file(const std::string& path, const json& defaults, const ItemCheck& check) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw input_error(path, "cannot open the job file");
  if (!defaults.is_null() && !defaults.is_object()) throw input_error(path, "the defaults must be a JSON object");
  for (const char* k : {"id", "input"})
    if (defaults.is_object() && defaults.contains(k))
      throw input_error(path, std::string("\"") + k + "\" cannot have a default (every item names its own)");
  const fs::path base = fs::absolute(path).parent_path();
  const bool csv = fs::path(path).extension() == ".csv";

  // Every record as (line, JSON object), or the line's parse error.
  std::vector<std::pair<int, json>> records;
  std::vector<std::pair<int, std::string>> errors;  // (line, problem)
  if (csv) {
    std::vector<std::string> header, row;
    int line = 1;
    if (!read_csv_record(in, header, line)) throw input_error(path, "the job file is empty");
    for (int start = line; read_csv_record(in, row, line); start = line) {
      if (row.size() == 1 && row[0].empty()) continue;
      if (row.size() != header.size()) {
        errors.push_back({start, str_cat(row.size(), " fields, the header has ", header.size())});
        continue;
      }
      json j = json::object();
      for (size_t i = 0; i < header.size(); ++i)
        if (!row[i].empty()) j[header[i]] = (header[i] == "id" || header[i] == "prompt" || header[i] == "input")
                                                 ? json(row[i]) : csv_value(row[i]);
      records.emplace_back(start, std::move(j));
    }
  } else {
    std::string text;
    for (int line = 1; std::getline(in, text); ++line) {
      const auto first = text.find_first_not_of(" \t\r");
      if (first == std::string::npos || text[first] == '#') continue;
      json j = json::parse(text, nullptr, false);
      if (j.is_discarded() || !j.is_object()) {
        errors.push_back({line, "not a JSON object"});
        continue;
      }
      records.emplace_back(line, std::move(j));
    }
  }
  if (records.empty() && errors.empty()) throw input_error(path, "the job file has no items");

  std::vector<JobItem> items;
  std::set<std::string> seen;
  for (auto& [line, j] : records) {
    std::vector<std::string> bad;
    JobItem item;
    item.line = line;
    json merged = defaults.is_object() ? defaults : json::object();
    for (auto it = j.begin(); it != j.end(); ++it) merged[it.key()] = it.value();
    if (!merged.contains("id") || !merged["id"].is_string() || !valid_id(merged["id"].get<std::string>())) {
      bad.push_back("\"id\" must be 1-100 characters of letters, digits, '.', '_', '-'");
    } else {
      item.id = merged["id"].get<std::string>();
      if (!seen.insert(item.id).second) bad.push_back("duplicate id \"" + item.id + "\"");
    }
    if (!merged.contains("input") || !merged["input"].is_string() || merged["input"].get<std::string>().empty()) {
      bad.push_back("\"input\" (the clipart file) is missing");
    } else {
      fs::path p = merged["input"].get<std::string>();
      if (p.is_relative()) p = base / p;
      item.input = p.lexically_normal().string();
      std::error_code ec;
      if (!fs::is_regular_file(item.input, ec)) bad.push_back("input " + item.input + " does not exist");
    }
    if (!merged.contains("prompt") || !merged["prompt"].is_string() || merged["prompt"].get<std::string>().empty())
      bad.push_back("\"prompt\" is missing");
    else
      item.prompt = merged["prompt"].get<std::string>();
    for (auto it = merged.begin(); it != merged.end(); ++it) {
      const std::string& k = it.key();
      if (k == "id" || k == "input" || k == "prompt") continue;
      if (k == "output" || k == "o" || k == "resume" || k == "stop-after" || k == "help") {
        bad.push_back("\"" + k + "\" is set by the batch itself, not per item");
        continue;
      }
      try {
        const auto a = option_args(k, it.value());
        item.args.insert(item.args.end(), a.begin(), a.end());
      } catch (const Error& e) {
        bad.push_back(e.what());
      }
    }
    // The options are checked whenever the item has a clipart and a prompt, so that one pass reports them too.
    if (check && !item.input.empty() && !item.prompt.empty()) {
      std::error_code ec;
      if (fs::is_regular_file(item.input, ec)) {
        const std::string why = check(item);
        if (!why.empty()) bad.push_back(why);
      }
    }
    for (const auto& b : bad) errors.push_back({line, b});
    if (bad.empty()) items.push_back(std::move(item));
  }
  if (!errors.empty()) {
    std::stable_sort(errors.begin(), errors.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    std::string msg = str_cat(errors.size(), " problem(s) in the job file:");
    for (const auto& [line, e] : errors) msg += str_cat("\n  line ", line, ": ", e);
    throw input_error(path, msg);
  }
  return items;
}

}  // namespace aniclipart::batch
