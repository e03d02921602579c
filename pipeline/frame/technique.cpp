#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <stdexcept>

#include "pipeline/frame/technique.hpp"
#include "pipeline/scene/input_error.hpp"
#include "pipeline/scene/json_reader.hpp"

namespace pipeline {

std::string ParamSpec::describe() const {
  std::string kind;
  switch (type) {
    case Type::Int:
      kind = "int in [" + std::to_string(static_cast<long long>(min)) + ", " +
             std::to_string(static_cast<long long>(max)) + "]";
      break;
    case Type::Float:
      kind = "number in [" + nlohmann::json(min).dump() + ", " + nlohmann::json(max).dump() + "]";
      break;
    case Type::Bool:
      kind = "true or false";
      break;
    case Type::Choice: {
      kind = "one of";
      for (const std::string& c : choices)
        kind += " " + c;
      break;
    }
  }
  return name + " (" + kind + ", default " + default_value.dump() + "): " + doc;
}

namespace param {

namespace {

// A declaration whose default breaks its own range is a programming error,
// caught when the table is built (at the first `penumbra list`).
ParamSpec checkedSpec(ParamSpec p) {
  bool ok = true;
  if (p.type == ParamSpec::Type::Int || p.type == ParamSpec::Type::Float) {
    const double v = p.default_value.get<double>();
    ok = p.min <= v && v <= p.max;
  } else if (p.type == ParamSpec::Type::Choice) {
    ok = std::find(p.choices.begin(), p.choices.end(), p.default_value.get<std::string>()) !=
         p.choices.end();
  }
  if (!ok) throw std::logic_error("parameter " + p.name + ": its default is not a valid value");
  return p;
}

}  // namespace

ParamSpec integer(std::string name, int min, int max, int default_value, std::string doc) {
  return checkedSpec({std::move(name),
                      ParamSpec::Type::Int,
                      default_value,
                      double(min),
                      double(max),
                      {},
                      std::move(doc)});
}
ParamSpec number(std::string name, double min, double max, double default_value, std::string doc) {
  return checkedSpec(
      {std::move(name), ParamSpec::Type::Float, default_value, min, max, {}, std::move(doc)});
}
ParamSpec flag(std::string name, bool default_value, std::string doc) {
  return {std::move(name), ParamSpec::Type::Bool, default_value, 0, 0, {}, std::move(doc)};
}
ParamSpec choice(std::string name, std::vector<std::string> choices, std::string default_value,
                 std::string doc) {
  return checkedSpec({std::move(name), ParamSpec::Type::Choice, std::move(default_value), 0, 0,
                      std::move(choices), std::move(doc)});
}

ParamSpec arithmetic(const std::string& exact_runs) {
  return choice("arithmetic", {"emulated", "exact"}, "emulated",
                "emulated: the GPU passes in their formats; exact: " + exact_runs +
                    ", the twin that splits the error into precision and algorithm");
}

}  // namespace param

int ParamValues::integer(const std::string& name) const {
  return values_.at(name).get<int>();
}
double ParamValues::number(const std::string& name) const {
  return values_.at(name).get<double>();
}
bool ParamValues::boolean(const std::string& name) const {
  return values_.at(name).get<bool>();
}
std::string ParamValues::choice(const std::string& name) const {
  return values_.at(name).get<std::string>();
}

namespace {

const ParamSpec* findParam(const TechniqueInfo& info, const std::string& name) {
  for (const ParamSpec& p : info.params)
    if (p.name == name) return &p;
  return nullptr;
}

std::string nearestParam(const TechniqueInfo& info, const std::string& name) {
  std::vector<std::string> names;
  for (const ParamSpec& p : info.params)
    names.push_back(p.name);
  return nearestWord(name, names);
}

nlohmann::json checked(const ParamSpec& spec, const JsonReader& j) {
  switch (spec.type) {
    case ParamSpec::Type::Int:
      return j.integer(static_cast<int>(spec.min), static_cast<int>(spec.max));
    case ParamSpec::Type::Float:
      return j.number(spec.min, spec.max);
    case ParamSpec::Type::Bool:
      return j.boolean();
    case ParamSpec::Type::Choice: {
      const std::string v = j.string();
      if (std::find(spec.choices.begin(), spec.choices.end(), v) == spec.choices.end()) {
        std::string list;
        for (const std::string& c : spec.choices)
          list += (list.empty() ? "" : ", ") + c;
        j.fail("'" + v + "' is not one of " + list);
      }
      return v;
    }
  }
  return nullptr;
}

// A --set value as JSON of the parameter's type ("16", "0.5", "true", "zpass").
nlohmann::json parseOverride(const ParamSpec& spec, const std::string& text) {
  if (spec.type == ParamSpec::Type::Choice) return text;
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error&) {
    return text;  // reported as a wrong type by checked()
  }
}

}  // namespace

ParamValues resolveParams(const TechniqueInfo& info, const nlohmann::json& from_scene,
                          const std::map<std::string, std::string>& overrides,
                          const std::string& where, const std::string& overrides_from) {
  ParamValues out;
  for (const ParamSpec& p : info.params)
    out.values_[p.name] = p.default_value;
  if (!from_scene.is_null()) {
    const JsonReader scene_params(from_scene, where, "techniques." + info.id);
    scene_params.expectObject();
    for (const auto& [name, value] : from_scene.items()) {
      const ParamSpec* spec = findParam(info, name);
      const JsonReader j = scene_params[name];
      if (spec == nullptr) {
        const std::string near = nearestParam(info, name);
        j.fail("unknown parameter of " + info.id +
               (near.empty() ? std::string() : " (did you mean '" + near + "'?)"));
      }
      out.values_[name] = checked(*spec, j);
    }
  }
  for (const auto& [name, text] : overrides) {
    const ParamSpec* spec = findParam(info, name);
    if (spec == nullptr) {
      const std::string near = nearestParam(info, name);
      throw InputError(overrides_from + " " + name + ": unknown parameter of " + info.id +
                       (near.empty() ? std::string() : " (did you mean '" + near + "'?)"));
    }
    const nlohmann::json v = parseOverride(*spec, text);
    out.values_[name] = checked(*spec, JsonReader(v, overrides_from, name));
  }
  return out;
}

}  // namespace pipeline
