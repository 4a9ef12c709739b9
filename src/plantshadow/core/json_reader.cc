#include "plantshadow/core/json_reader.h"

#include <cmath>

namespace plantshadow {

Result<JsonReader::json> JsonReader::Parse(const std::string& text, const std::string& source) {
  try {
    return json::parse(text);
  } catch (const json::parse_error& e) {
    return MakeError(ErrorCode::kParse, source + ": not valid JSON: " + e.what());
  }
}

const JsonReader::json* JsonReader::Field(const json& obj, const std::string& path, const char* key) {
  if (!obj.is_object()) return Fail(path, "expected an object");
  auto it = obj.find(key);
  if (it == obj.end()) return Fail(path + "." + key, "missing field");
  return &*it;
}

double JsonReader::Number(const json& obj, const std::string& path, const char* key) {
  const json* v = Field(obj, path, key);
  if (!v) return 0.0;
  if (!v->is_number() || !std::isfinite(v->get<double>())) {
    Fail(path + "." + key, "expected a finite number");
    return 0.0;
  }
  return v->get<double>();
}

std::string JsonReader::String(const json& obj, const std::string& path, const char* key) {
  const json* v = Field(obj, path, key);
  if (!v) return {};
  if (!v->is_string()) {
    Fail(path + "." + key, "expected a string");
    return {};
  }
  return v->get<std::string>();
}

bool JsonReader::Bool(const json& obj, const std::string& path, const char* key) {
  const json* v = Field(obj, path, key);
  if (!v) return false;
  if (!v->is_boolean()) {
    Fail(path + "." + key, "expected true or false");
    return false;
  }
  return v->get<bool>();
}

int JsonReader::Int(const json& obj, const std::string& path, const char* key) {
  const json* v = Field(obj, path, key);
  if (!v) return 0;
  if (!v->is_number_integer()) {
    Fail(path + "." + key, "expected an integer");
    return 0;
  }
  return v->get<int>();
}

const JsonReader::json* JsonReader::Array(const json& obj, const std::string& path, const char* key) {
  const json* v = Field(obj, path, key);
  if (!v) return nullptr;
  if (!v->is_array()) return Fail(path + "." + key, "expected a list");
  return v;
}

std::vector<int> JsonReader::IntList(const json& obj, const std::string& path, const char* key) {
  std::vector<int> out;
  const json* a = Array(obj, path, key);
  if (!a) return out;
  for (size_t i = 0; i < a->size(); ++i) {
    if (!(*a)[i].is_number_integer()) {
      Fail(path + "." + key + "[" + std::to_string(i) + "]", "expected an integer tag id");
      return out;
    }
    out.push_back((*a)[i].get<int>());
  }
  return out;
}

const JsonReader::json* JsonReader::Fail(const std::string& path, const std::string& what) {
  if (!error_) error_ = MakeError(ErrorCode::kParse, source_ + ": " + path + ": " + what);
  return nullptr;
}

bool JsonReader::ReadNumbers(const json& a, const std::string& path, int n, double* out) {
  if (!a.is_array() || a.size() != static_cast<size_t>(n)) {
    Fail(path, "expected a list of " + std::to_string(n) + " numbers");
    return false;
  }
  for (int i = 0; i < n; ++i) {
    const json& x = a[static_cast<size_t>(i)];
    if (!x.is_number() || !std::isfinite(x.get<double>())) {
      Fail(path + "[" + std::to_string(i) + "]", "expected a finite number");
      return false;
    }
    out[i] = x.get<double>();
  }
  return true;
}

}  // namespace plantshadow
