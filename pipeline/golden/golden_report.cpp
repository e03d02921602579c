#include "pipeline/golden/golden_report.hpp"

#include <cstdio>
#include <sstream>

#include "pipeline/frame/build_info.hpp"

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
    list.push_back(
        {{"name", c.name}, {"status", c.status}, {"messages", c.messages}, {"seconds", c.seconds}});
  }
  return {{"penumbra", buildInfoJson()},
          {"golden_dir", dir},
          {"manifest_cases", manifest_cases},
          {"checked", cases.size()},
          {"failures", failures()},
          {"errors", errors()},
          {"stale", stale},
          {"cases", list}};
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
    << "  <testsuite name=\"penumbra golden " << xmlEscape(dir) << "\" tests=\"" << cases.size()
    << "\" failures=\"" << failures() << "\" errors=\"" << errors() << "\" time=\"" << seconds
    << "\">\n";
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
