#include "pipeline/scene/json_reader.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "pipeline/scene/input_error.hpp"

namespace pipeline {
namespace {

std::string typeName(const nlohmann::json& j) {
  if (j.is_number()) return "a number";
  if (j.is_string()) return "a string";
  if (j.is_boolean()) return "a boolean";
  if (j.is_array()) return "an array";
  if (j.is_object()) return "an object";
  return "null";
}

size_t editDistance(std::string_view a, std::string_view b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j)
    row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diag = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

}  // namespace

std::string nearestWord(std::string_view word, std::initializer_list<std::string_view> candidates) {
  return nearestWord(word, std::vector<std::string>(candidates.begin(), candidates.end()));
}

std::string nearestWord(std::string_view word, const std::vector<std::string>& candidates) {
  std::string best;
  size_t best_d = std::max<size_t>(3, word.size() / 2) + 1;
  for (const std::string& c : candidates) {
    const size_t d = editDistance(word, c);
    if (d < best_d) {
      best_d = d;
      best = c;
    }
  }
  return best;
}

JsonReader::JsonReader(const nlohmann::json& value, std::string where, std::string path)
    : value_(&value), where_(std::move(where)), path_(std::move(path)) {}

void JsonReader::fail(const std::string& what) const {
  throw InputError(where_ + ": " + (path_.empty() ? std::string("(top level)") : path_) + ": " +
                   what);
}

void JsonReader::expectObject() const {
  if (!value_->is_object()) fail("expected an object, got " + typeName(*value_));
}

void JsonReader::expectArray() const {
  if (!value_->is_array()) fail("expected an array, got " + typeName(*value_));
}

void JsonReader::keys(std::initializer_list<std::string_view> allowed) const {
  expectObject();
  for (const auto& [key, v] : value_->items()) {
    if (std::find(allowed.begin(), allowed.end(), key) != allowed.end()) continue;
    const std::string near = nearestWord(key, allowed);
    JsonReader(v, where_, path_.empty() ? key : path_ + "." + key)
        .fail("unknown key '" + key + "'" +
              (near.empty() ? std::string() : " (did you mean '" + near + "'?)"));
  }
}

bool JsonReader::has(std::string_view key) const {
  expectObject();
  return value_->contains(key);
}

JsonReader JsonReader::operator[](std::string_view key) const {
  expectObject();
  const std::string child = path_.empty() ? std::string(key) : path_ + "." + std::string(key);
  const auto it = value_->find(key);
  if (it == value_->end()) JsonReader(*value_, where_, child).fail("missing");
  return JsonReader(*it, where_, child);
}

size_t JsonReader::size() const {
  expectArray();
  return value_->size();
}

JsonReader JsonReader::operator[](size_t index) const {
  expectArray();
  return JsonReader((*value_)[index], where_, path_ + "[" + std::to_string(index) + "]");
}

double JsonReader::number(double lo, double hi) const {
  if (!value_->is_number()) fail("expected a number, got " + typeName(*value_));
  const double v = value_->get<double>();
  if (!std::isfinite(v)) fail("not finite");
  if (v < lo || v > hi) {
    fail("must be in [" + nlohmann::json(lo).dump() + ", " + nlohmann::json(hi).dump() + "], got " +
         value_->dump());
  }
  return v;
}

int JsonReader::integer(int lo, int hi) const {
  if (!value_->is_number_integer()) fail("expected an integer, got " + value_->dump());
  const int64_t v = value_->get<int64_t>();
  if (v < lo || v > hi) {
    fail("must be an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " +
         value_->dump());
  }
  return static_cast<int>(v);
}

bool JsonReader::boolean() const {
  if (!value_->is_boolean()) fail("expected true or false, got " + typeName(*value_));
  return value_->get<bool>();
}

std::string JsonReader::string() const {
  if (!value_->is_string()) fail("expected a string, got " + typeName(*value_));
  return value_->get<std::string>();
}

glm::dvec3 JsonReader::vec3() const {
  if (!value_->is_array() || value_->size() != 3) fail("expected [x, y, z]");
  glm::dvec3 v;
  for (int k = 0; k < 3; ++k)
    v[k] = (*this)[static_cast<size_t>(k)].number(-1e30, 1e30);
  return v;
}

nlohmann::json parseJson(const std::string& text, const std::string& where) {
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    // Line and column of the byte where parsing stopped.
    size_t line = 1, column = 1;
    for (size_t i = 0; i + 1 < e.byte && i < text.size(); ++i) {
      if (text[i] == '\n') {
        ++line;
        column = 1;
      } else {
        ++column;
      }
    }
    std::string what = e.what();
    const size_t colon = what.rfind(": ");
    if (colon != std::string::npos) what = what.substr(colon + 2);
    throw InputError(where + ":" + std::to_string(line) + ":" + std::to_string(column) +
                     ": malformed JSON: " + what);
  } catch (const nlohmann::json::exception& e) {  // e.g. a number overflowing double
    std::string what = e.what();
    const size_t bracket = what.find("] ");
    if (bracket != std::string::npos) what = what.substr(bracket + 2);
    throw InputError(where + ": malformed JSON: " + what);
  }
}

}  // namespace pipeline
