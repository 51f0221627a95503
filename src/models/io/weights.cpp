// WeightIndex (single or sharded safetensors) and the strict module loader.
#include "aniclipart/models/io/weights.h"

#include <ATen/ATen.h>
#include <torch/nn/module.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <set>

#include "aniclipart/core/atomic_file.h"
#include "aniclipart/core/error.h"

namespace fs = std::filesystem;

namespace aniclipart::models {
namespace {

bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

std::string shape_text(at::IntArrayRef shape) {
  std::string s = "[";
  for (size_t i = 0; i < shape.size(); ++i) s += (i ? ", " : "") + std::to_string(shape[i]);
  return s + "]";
}

bool matches_any(const std::string& key, const std::vector<std::string>& patterns) {
  for (const auto& p : patterns) {
    if (!p.empty() && p[0] == '*') {
      if (ends_with(key, p.substr(1))) return true;
    } else if (key == p) {
      return true;
    }
  }
  return false;
}

std::string type_name(at::ScalarType t) {
  at::ScalarType probe;
  for (const char* n : {"F64", "F32", "F16", "BF16", "I64", "I32", "I16", "I8", "U8", "BOOL"})
    if (safetensors_dtype(n, &probe) && probe == t) return n;
  return c10::toString(t);
}

}  // namespace

WeightIndex WeightIndex::open(const std::string& path) {
  WeightIndex idx;
  idx.path_ = path;
  if (!ends_with(path, ".json")) {
    idx.files_.push_back(SafetensorsFile::open(path));
    for (const auto& t : idx.files_[0].tensors()) idx.where_[t.name] = {0, &t};
    return idx;
  }
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(core::read_file(path));
  } catch (const Error&) {
    throw;
  } catch (const std::exception& e) {
    throw input_error(path, str_cat("not valid JSON: ", e.what()));
  }
  if (!j.is_object() || !j.contains("weight_map") || !j["weight_map"].is_object())
    throw input_error(path, "a safetensors index must be a JSON object with a \"weight_map\" object");
  const fs::path dir = fs::path(path).parent_path();
  std::map<std::string, size_t> shard_of_file;
  std::vector<std::string> problems;
  std::map<std::string, std::string> key_to_shard;
  for (auto it = j["weight_map"].begin(); it != j["weight_map"].end(); ++it) {
    if (!it.value().is_string()) {
      problems.push_back("weight_map[\"" + it.key() + "\"] is not a file name");
      continue;
    }
    key_to_shard[it.key()] = it.value().get<std::string>();
  }
  for (const auto& [key, shard] : key_to_shard) {
    if (shard_of_file.count(shard)) continue;
    const std::string shard_path = (dir / shard).string();
    try {
      idx.files_.push_back(SafetensorsFile::open(shard_path));
      shard_of_file[shard] = idx.files_.size() - 1;
    } catch (const Error& e) {
      problems.push_back(str_cat("shard ", shard, ": ", e.what()));
      shard_of_file[shard] = static_cast<size_t>(-1);
    }
  }
  for (size_t i = 0; i < idx.files_.size(); ++i)
    for (const auto& t : idx.files_[i].tensors()) {
      auto [pos, fresh] = idx.where_.emplace(t.name, std::make_pair(i, &t));
      if (!fresh)
        problems.push_back(str_cat("key '", t.name, "' is in two shards: ", idx.files_[pos->second.first].path(), " and ",
                                   idx.files_[i].path()));
    }
  for (const auto& [key, shard] : key_to_shard) {
    const size_t f = shard_of_file[shard];
    if (f == static_cast<size_t>(-1)) continue;
    auto w = idx.where_.find(key);
    if (w == idx.where_.end())
      problems.push_back(str_cat("key '", key, "' is assigned to shard ", shard, " but no shard holds it"));
    else if (w->second.first != f)
      problems.push_back(str_cat("key '", key, "' is assigned to shard ", shard, " but found in ",
                                 idx.files_[w->second.first].path()));
  }
  if (!problems.empty()) {
    std::string msg = str_cat("invalid sharded checkpoint (", problems.size(), " problems):");
    for (const auto& p : problems) msg += "\n  " + p;
    throw input_error(path, msg);
  }
  return idx;
}

std::vector<std::string> WeightIndex::keys() const {
  std::vector<std::string> k;
  k.reserve(where_.size());
  for (const auto& [key, w] : where_) k.push_back(key);
  return k;
}

const TensorInfo& WeightIndex::info(const std::string& key) const {
  auto it = where_.find(key);
  if (it == where_.end()) throw input_error(path_, "no tensor named '" + key + "'");
  return *it->second.second;
}

const std::string& WeightIndex::file_of(const std::string& key) const {
  auto it = where_.find(key);
  if (it == where_.end()) throw input_error(path_, "no tensor named '" + key + "'");
  return files_[it->second.first].path();
}

at::Tensor WeightIndex::tensor(const std::string& key) const {
  auto it = where_.find(key);
  if (it == where_.end()) throw input_error(path_, "no tensor named '" + key + "'");
  return files_[it->second.first].tensor(key);
}

std::string find_weights_file(const std::string& dir, const std::string& stem, const std::string& variant) {
  std::vector<std::string> tried;
  auto candidates = [&](const std::string& v) {
    const std::string base = v.empty() ? stem : stem + "." + v;
    return std::vector<std::string>{base + ".safetensors", base + ".safetensors.index.json"};
  };
  std::vector<std::string> names = candidates(variant);
  if (variant.empty())
    for (const auto& n : candidates("fp16")) names.push_back(n);
  for (const auto& n : names) {
    const fs::path p = fs::path(dir) / n;
    tried.push_back(n);
    std::error_code ec;
    if (fs::is_regular_file(p, ec)) return p.string();
  }
  std::string msg = "no safetensors weights found; looked for";
  for (const auto& t : tried) msg += " " + t;
  const std::string bin = (variant.empty() ? stem : stem + "." + variant) + ".bin";
  std::error_code ec;
  if (fs::exists(fs::path(dir) / (stem == "model" ? "pytorch_model.bin" : bin), ec))
    msg += " (a PyTorch .bin pickle is present, but only .safetensors is supported: convert it with safetensors)";
  throw input_error(dir, msg);
}

std::vector<std::pair<std::string, std::vector<int64_t>>> module_key_shapes(const torch::nn::Module& module) {
  std::vector<std::pair<std::string, std::vector<int64_t>>> out;
  for (const auto& p : module.named_parameters(true)) out.emplace_back(p.key(), p.value().sizes().vec());
  for (const auto& b : module.named_buffers(true)) out.emplace_back(b.key(), b.value().sizes().vec());
  return out;
}

WeightLoadReport load_weights(torch::nn::Module& module, const WeightIndex& weights, const WeightLoadOptions& options) {
  WeightLoadReport report;
  std::map<std::string, at::Tensor> targets;
  for (auto& p : module.named_parameters(true)) targets.emplace(p.key(), p.value());
  for (auto& b : module.named_buffers(true)) targets.emplace(b.key(), b.value());

  std::vector<std::string> missing, unexpected, misshaped;
  std::vector<std::pair<at::Tensor, std::string>> copies;  // (target, checkpoint key)
  std::set<std::string> provided;
  for (const std::string& ckpt_key : weights.keys()) {
    const std::string key = options.rename ? options.rename(ckpt_key) : ckpt_key;
    if (key != ckpt_key) report.renamed.push_back(ckpt_key + " -> " + key);
    auto it = targets.find(key);
    if (it == targets.end()) {
      if (matches_any(key, options.ignore) || matches_any(ckpt_key, options.ignore))
        report.ignored.push_back(ckpt_key);
      else
        unexpected.push_back(str_cat("unexpected key '", ckpt_key, "' ", shape_text(weights.info(ckpt_key).shape), " ",
                                     weights.info(ckpt_key).dtype_name, key != ckpt_key ? " (as '" + key + "')" : ""));
      continue;
    }
    if (!provided.insert(key).second) {
      unexpected.push_back(str_cat("key '", ckpt_key, "' maps to '", key, "', which another checkpoint key already fills"));
      continue;
    }
    const TensorInfo& info = weights.info(ckpt_key);
    const at::Tensor& target = it->second;
    const bool scalar_ok = target.dim() == 0 && info.shape.size() == 1 && info.shape[0] == 1;
    if (target.sizes() != at::IntArrayRef(info.shape) && !scalar_ok) {
      misshaped.push_back(str_cat("key '", ckpt_key, "': expected shape ", shape_text(target.sizes()), " (",
                                  type_name(target.scalar_type()), "), file has ", shape_text(info.shape), " (",
                                  info.dtype_name, ")"));
      continue;
    }
    const bool tf = at::isFloatingType(target.scalar_type()), cf = at::isFloatingType(info.dtype);
    if (tf != cf) {
      misshaped.push_back(str_cat("key '", ckpt_key, "': expected dtype ", type_name(target.scalar_type()), " ",
                                  shape_text(target.sizes()), ", file has ", info.dtype_name));
      continue;
    }
    copies.emplace_back(target, ckpt_key);
  }
  for (const auto& [key, t] : targets)
    if (!provided.count(key) && !matches_any(key, options.optional))
      missing.push_back(str_cat("missing key '", key, "' (expected shape ", shape_text(t.sizes()), ", ",
                                type_name(t.scalar_type()), ")"));
  const size_t n = missing.size() + unexpected.size() + misshaped.size();
  if (n) {
    std::string msg = str_cat("checkpoint does not match the model (", missing.size(), " missing, ", unexpected.size(),
                              " unexpected, ", misshaped.size(), " mis-shaped or mistyped):");
    for (const auto* list : {&missing, &unexpected, &misshaped})
      for (const auto& line : *list) msg += "\n  " + line;
    throw input_error(weights.path(), msg);
  }
  at::NoGradGuard no_grad;
  for (auto& [target, ckpt_key] : copies) {
    at::Tensor src = weights.tensor(ckpt_key);
    if (target.dim() == 0) src = src.reshape({});
    target.copy_(src);
    ++report.loaded;
  }
  return report;
}

}  // namespace aniclipart::models
