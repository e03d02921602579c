// Strict reading of JSON input (scene files, technique parameters, sweep
// files): every value is reached through a JsonReader that knows its path
// (`lights[0].radius`), so a wrong type, a value out of range or an unknown
// key (with the nearest valid key suggested) is an InputError of one line:
// "FILE: PATH: what".
#pragma once

#include <initializer_list>
#include <string>
#include <string_view>
#include <vector>

#include <glm/vec3.hpp>
#include <nlohmann/json.hpp>

namespace pipeline {

class JsonReader {
 public:
  JsonReader(const nlohmann::json& value, std::string where, std::string path = "");

  const nlohmann::json& value() const { return *value_; }
  const std::string& path() const { return path_; }
  [[noreturn]] void fail(const std::string& what) const;

  // Objects. keys() refuses any key outside `allowed`.
  void keys(std::initializer_list<std::string_view> allowed) const;
  bool has(std::string_view key) const;
  JsonReader operator[](std::string_view key) const;  // missing -> error
  // Arrays.
  size_t size() const;
  JsonReader operator[](size_t index) const;

  double number(double lo, double hi) const;  // finite, in [lo, hi]
  int integer(int lo, int hi) const;
  bool boolean() const;
  std::string string() const;
  glm::dvec3 vec3() const;  // [x, y, z], finite
  void expectObject() const;
  void expectArray() const;

 private:
  const nlohmann::json* value_;
  std::string where_, path_;
};

// Parses text as JSON; a syntax error is an InputError "WHERE:LINE:COLUMN: ...".
nlohmann::json parseJson(const std::string& text, const std::string& where);

// The candidate closest to `word` by edit distance ("" if none is close).
std::string nearestWord(std::string_view word, std::initializer_list<std::string_view> candidates);
std::string nearestWord(std::string_view word, const std::vector<std::string>& candidates);

}  // namespace pipeline
