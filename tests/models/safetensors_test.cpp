// safetensors reader/writer: round trips, header validation, every problem reported at once.
#include "aniclipart/models/io/safetensors.h"

#include <ATen/ATen.h>
#include <gtest/gtest.h>

#include <fstream>

#include "aniclipart/core/error.h"
#include "test_paths.h"

using namespace aniclipart;
using namespace aniclipart::models;

namespace {

std::string tmp(const std::string& name) { return test::temp_dir() + "/aniclipart_models_" + name; }

void write_raw(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary);
  out << bytes;
}

// Builds a file from a literal JSON header and a data section.
std::string raw_file(const std::string& header, const std::string& data) {
  std::string out;
  uint64_t n = header.size();
  for (int i = 0; i < 8; ++i) out.push_back(static_cast<char>((n >> (8 * i)) & 0xff));
  return out + header + data;
}

std::string error_of(const std::string& path) {
  try {
    SafetensorsFile::open(path);
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::BadInput);
    return e.what();
  }
  ADD_FAILURE() << "no error for " << path;
  return "";
}

}  // namespace

TEST(safetensors, write_then_read_round_trips_every_dtype) {
  std::vector<std::pair<std::string, at::Tensor>> ts = {
      {"f32", at::arange(6, at::kFloat).reshape({2, 3})},
      {"f16", at::arange(4, at::kFloat).to(at::kHalf)},
      {"bf16", at::arange(4, at::kFloat).to(at::kBFloat16)},
      {"i64", at::arange(5, at::kLong)},
      {"i32", at::arange(3, at::kInt)},
      {"u8", at::arange(7, at::kByte)},
      {"b", at::ones({2}, at::kBool)},
      {"f64_scalar", at::scalar_tensor(2.5, at::kDouble)},
      {"empty", at::empty({0, 4}, at::kFloat)},
  };
  const std::string path = tmp("roundtrip.safetensors");
  safetensors_write(path, ts, {{"info", "hello"}});
  SafetensorsFile f = SafetensorsFile::open(path);
  ASSERT_EQ(f.tensors().size(), ts.size());
  EXPECT_EQ(f.metadata().at("info"), "hello");
  for (const auto& [name, t] : ts) {
    at::Tensor r = f.tensor(name);
    EXPECT_EQ(r.scalar_type(), t.scalar_type()) << name;
    EXPECT_EQ(r.sizes(), t.sizes()) << name;
    EXPECT_TRUE(at::equal(r, t)) << name;
  }
  EXPECT_EQ(f.find("nope"), nullptr);
  EXPECT_THROW(f.tensor("nope"), Error);
}

TEST(safetensors, open_reads_reference_fixture) {
  SafetensorsFile f = SafetensorsFile::open(test::shared_path("fixtures/parity/text_encoder.safetensors"));
  const TensorInfo* ids = f.find("input_ids");
  ASSERT_NE(ids, nullptr);
  EXPECT_EQ(ids->dtype, at::kLong);
  EXPECT_EQ(ids->shape, (std::vector<int64_t>{3, 77}));
  EXPECT_EQ(f.tensor("input_ids")[0][0].item<int64_t>(), 49406);
  EXPECT_EQ(f.find("last_hidden_state")->dtype, at::kDouble);
  EXPECT_NE(f.metadata().count("info"), 0u);
}

TEST(safetensors, tensor_views_outlive_the_file_handle) {
  const std::string path = tmp("view.safetensors");
  safetensors_write(path, {{"x", at::arange(10, at::kFloat)}});
  at::Tensor x = SafetensorsFile::open(path).tensor("x");
  x.mul_(2);  // copy-on-write mapping: allowed, the file is untouched
  EXPECT_FLOAT_EQ(x[9].item<float>(), 18.f);
  EXPECT_FLOAT_EQ(SafetensorsFile::open(path).tensor("x")[9].item<float>(), 9.f);
}

TEST(safetensors, open_rejects_truncated_file) {
  const std::string path = tmp("trunc.safetensors");
  safetensors_write(path, {{"a", at::ones({64}, at::kFloat)}, {"b", at::ones({64}, at::kFloat)}});
  std::ifstream in(path, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), {});
  write_raw(path, bytes.substr(0, bytes.size() - 100));
  const std::string msg = error_of(path);
  EXPECT_NE(msg.find(path), std::string::npos);
  EXPECT_NE(msg.find("tensor 'b'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("truncated"), std::string::npos) << msg;
  write_raw(path, bytes.substr(0, 5));
  EXPECT_NE(error_of(path).find("truncated"), std::string::npos);
  write_raw(path, bytes.substr(0, 20));
  EXPECT_NE(error_of(path).find("header length"), std::string::npos);
}

TEST(safetensors, open_reports_every_header_problem_at_once) {
  const std::string header =
      R"({"a":{"dtype":"F32","shape":[2,2],"data_offsets":[0,12]},)"   // size ≠ shape × 4
      R"("b":{"dtype":"F8_E4M3","shape":[1],"data_offsets":[12,13]},)"  // unsupported dtype
      R"("c":{"dtype":"F32","shape":[1],"data_offsets":[8,200]},)"      // beyond the data
      R"("d":{"dtype":"I64","shape":[-1],"data_offsets":[0,8]}})";      // negative dim
  const std::string path = tmp("bad_header.safetensors");
  write_raw(path, raw_file(header, std::string(16, '\0')));
  const std::string msg = error_of(path);
  for (const char* key : {"tensor 'a'", "tensor 'b'", "tensor 'c'", "tensor 'd'"})
    EXPECT_NE(msg.find(key), std::string::npos) << key << " in " << msg;
  EXPECT_NE(msg.find("4 problems"), std::string::npos) << msg;
}

TEST(safetensors, open_rejects_overlapping_and_gapped_offsets) {
  const std::string overlap =
      R"({"a":{"dtype":"F32","shape":[2],"data_offsets":[0,8]},"b":{"dtype":"F32","shape":[2],"data_offsets":[4,12]}})";
  const std::string path = tmp("overlap.safetensors");
  write_raw(path, raw_file(overlap, std::string(12, '\0')));
  EXPECT_NE(error_of(path).find("overlap"), std::string::npos);
  const std::string gap =
      R"({"a":{"dtype":"F32","shape":[1],"data_offsets":[0,4]},"b":{"dtype":"F32","shape":[1],"data_offsets":[8,12]}})";
  write_raw(path, raw_file(gap, std::string(12, '\0')));
  EXPECT_NE(error_of(path).find("gap"), std::string::npos);
  const std::string trailing = R"({"a":{"dtype":"F32","shape":[1],"data_offsets":[0,4]}})";
  write_raw(path, raw_file(trailing, std::string(12, '\0')));
  EXPECT_NE(error_of(path).find("cover"), std::string::npos);
}

TEST(safetensors, open_rejects_non_json_and_missing_file) {
  const std::string path = tmp("notjson.safetensors");
  write_raw(path, raw_file("{not json", ""));
  EXPECT_NE(error_of(path).find("JSON"), std::string::npos);
  EXPECT_NE(error_of(tmp("does_not_exist.safetensors")).find("cannot open"), std::string::npos);
}

TEST(safetensors, serialize_rejects_duplicate_names) {
  EXPECT_THROW(safetensors_serialize({{"a", at::ones({1})}, {"a", at::ones({1})}}), Error);
}

TEST(shape_string, matches_manifest_format) {
  EXPECT_EQ(shape_string({320, 4, 3, 3}), "320x4x3x3");
  EXPECT_EQ(shape_string({}), "scalar");
  EXPECT_EQ(shape_string({7}), "7");
}
