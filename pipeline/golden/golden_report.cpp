#include "pipeline/golden/golden_report.hpp"

#include <algorithm>
#include <cstdio>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

#include "pipeline/frame/build_info.hpp"
#include "pipeline/scene/input_error.hpp"

namespace pipeline {

int GoldenReport::failures() const {
  int n = 0;
  for (const GoldenCaseResult& c : cases)
    n += !c.passed() && c.status != "cannot-render";
  return n;
}

int GoldenReport::errors() const {
  int n = 0;
  for (const GoldenCaseResult& c : cases)
    n += c.status == "cannot-render";
  return n;
}

nlohmann::json GoldenReport::json() const {
  nlohmann::json list = nlohmann::json::array();
  for (const GoldenCaseResult& c : cases) {
    list.push_back({{"index", c.index},
                    {"name", c.name},
                    {"status", c.status},
                    {"messages", c.messages},
                    {"seconds", c.seconds}});
  }
  return {{"penumbra", buildInfoJson()},
          {"golden_dir", dir},
          {"manifest_cases", manifest_cases},
          {"shard", std::to_string(shard) + "/" + std::to_string(shards)},
          {"missing_shards", missing_shards},
          {"checked", cases.size()},
          {"failures", failures() + static_cast<int>(missing_shards.size())},
          {"errors", errors()},
          {"stale", stale},
          {"cases", list}};
}

GoldenReport GoldenReport::fromJson(const nlohmann::json& j, const std::string& where) {
  GoldenReport r;
  try {
    r.dir = j.at("golden_dir").get<std::string>();
    r.manifest_cases = j.at("manifest_cases").get<size_t>();
    const std::string shard = j.at("shard").get<std::string>();
    const size_t slash = shard.find('/');
    if (slash == std::string::npos) throw std::invalid_argument("shard");
    r.shard = std::stoi(shard.substr(0, slash));
    r.shards = std::stoi(shard.substr(slash + 1));
    r.stale = j.at("stale").get<std::vector<std::string>>();
    r.missing_shards = j.at("missing_shards").get<std::vector<int>>();
    for (const nlohmann::json& c : j.at("cases")) {
      r.cases.push_back({c.at("index").get<size_t>(), c.at("name").get<std::string>(),
                         c.at("status").get<std::string>(),
                         c.at("messages").get<std::vector<std::string>>(),
                         c.at("seconds").get<double>()});
    }
  } catch (const std::exception&) {
    throw InputError(where + ": not a report of penumbra golden check --json");
  }
  return r;
}

GoldenReport mergeGoldenReports(const std::vector<GoldenReport>& parts,
                                const std::vector<std::string>& where) {
  GoldenReport all;
  all.dir = parts.front().dir;
  all.manifest_cases = parts.front().manifest_cases;
  all.shards = parts.front().shards;
  std::map<int, std::string> seen;
  std::set<std::string> stale;
  for (size_t i = 0; i < parts.size(); ++i) {
    const GoldenReport& p = parts[i];
    if (p.dir != all.dir || p.manifest_cases != all.manifest_cases)
      throw InputError(where[i] + ": a report of " + p.dir + " (" +
                       std::to_string(p.manifest_cases) + " cases), not of " + all.dir + " (" +
                       std::to_string(all.manifest_cases) + ")");
    const std::string name = std::to_string(p.shard) + "/" + std::to_string(p.shards);
    if (p.shards != all.shards)
      throw InputError(where[i] + ": shard " + name + ", but " + where[0] + " splits the cases " +
                       std::to_string(all.shards) + " ways");
    if (seen.count(p.shard))
      throw InputError(where[i] + ": shard " + name + " given twice (also " + seen[p.shard] + ")");
    seen[p.shard] = where[i];
    all.cases.insert(all.cases.end(), p.cases.begin(), p.cases.end());
    stale.insert(p.stale.begin(), p.stale.end());
  }
  std::sort(all.cases.begin(), all.cases.end(),
            [](const GoldenCaseResult& a, const GoldenCaseResult& b) { return a.index < b.index; });
  for (size_t i = 1; i < all.cases.size(); ++i)
    if (all.cases[i].index == all.cases[i - 1].index)
      throw InputError("golden merge: case " + all.cases[i].name + " is in two reports");
  for (int s = 0; s < all.shards; ++s)
    if (!seen.count(s)) all.missing_shards.push_back(s);
  all.stale.assign(stale.begin(), stale.end());
  return all;
}

std::string xmlEscape(const std::string& text) {
  std::string out;
  for (const char ch : text) {
    switch (ch) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&apos;";
        break;
      default:
        if (static_cast<unsigned char>(ch) >= 0x20 || ch == '\t' || ch == '\n') out += ch;
    }
  }
  return out;
}

std::string GoldenReport::junit() const {
  double total = 0.0;
  for (const GoldenCaseResult& c : cases)
    total += c.seconds;
  std::ostringstream x;
  char seconds[32];
  std::snprintf(seconds, sizeof seconds, "%.3f", total);
  x << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
    << "<testsuites>\n"
    << "  <testsuite name=\"penumbra golden " << xmlEscape(dir) << "\" tests=\""
    << cases.size() + missing_shards.size() << "\" failures=\""
    << failures() + static_cast<int>(missing_shards.size()) << "\" errors=\"" << errors()
    << "\" time=\"" << seconds << "\">\n";
  for (const int s : missing_shards) {
    const std::string name = "shard " + std::to_string(s) + "/" + std::to_string(shards);
    x << "    <testcase classname=\"golden\" name=\"" << name << "\">\n      <failure "
      << "type=\"missing-shard\" message=\"" << name << ": no report, its cases unchecked\"/>\n"
      << "    </testcase>\n";
  }
  for (const GoldenCaseResult& c : cases) {
    std::snprintf(seconds, sizeof seconds, "%.3f", c.seconds);
    x << "    <testcase classname=\"golden\" name=\"" << xmlEscape(c.name) << "\" time=\""
      << seconds << "\"";
    if (c.passed()) {
      x << "/>\n";
      continue;
    }
    std::string body;
    for (const std::string& m : c.messages)
      body += m + "\n";
    const char* tag = c.status == "cannot-render" ? "error" : "failure";
    x << ">\n      <" << tag << " type=\"" << c.status << "\" message=\""
      << xmlEscape(c.messages.empty() ? c.status : c.messages.front()) << "\">" << xmlEscape(body)
      << "</" << tag << ">\n    </testcase>\n";
  }
  x << "  </testsuite>\n</testsuites>\n";
  return x.str();
}

}  // namespace pipeline
