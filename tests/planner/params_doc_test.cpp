// docs/planner.md's parameter table against hapFields(), and its FollowerParams paragraph against
// followerFields(): a field added, renamed, re-ranged or re-defaulted in one and not the other
// fails here.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "planner/params.h"

namespace hapsim::planner {
namespace {

std::string readDoc() {
  std::ifstream in(std::string(HAPSIM_SOURCE_DIR) + "/docs/planner.md");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// the text of the section that starts with `heading`, up to the next "## "
std::string section(const std::string& doc, const std::string& heading) {
  const std::size_t at = doc.find(heading);
  if (at == std::string::npos) return "";
  const std::size_t end = doc.find("\n## ", at + heading.size());
  return doc.substr(at, end == std::string::npos ? std::string::npos : end - at);
}

// cells of a markdown table row, split on | but not on \|
std::vector<std::string> cells(const std::string& row) {
  std::vector<std::string> out;
  std::string cur;
  for (std::size_t i = 0; i < row.size(); ++i) {
    if (row[i] == '\\' && i + 1 < row.size() && row[i + 1] == '|') {
      cur += '|';
      ++i;
    } else if (row[i] == '|') {
      out.push_back(cur);
      cur.clear();
    } else {
      cur += row[i];
    }
  }
  out.push_back(cur);
  for (std::string& c : out) {
    const std::size_t a = c.find_first_not_of(' '), b = c.find_last_not_of(' ');
    c = a == std::string::npos ? "" : c.substr(a, b - a + 1);
  }
  return out;
}

std::vector<std::string> all(const std::string& s, const std::regex& re) {
  std::vector<std::string> out;
  for (auto it = std::sregex_iterator(s.begin(), s.end(), re); it != std::sregex_iterator(); ++it)
    out.push_back((*it)[1].str());
  return out;
}

// a range end as the docs write it: 0.5, 1000, 1e6, inf, or the name of a field
std::string end(double v, const char* field) {
  if (field) return field;
  if (std::isinf(v)) return "inf";
  for (int k = 5; k <= 12; ++k)
    if (v == std::pow(10.0, k)) return "1e" + std::to_string(k);
  std::ostringstream os;
  os << v;
  return os.str();
}

// `name`, built with += (GCC 12 warns -Wrestrict on "`" + std::string(...))
std::string backticked(const char* name) {
  std::string s(1, '`');
  s += name;
  s += '`';
  return s;
}

std::string interval(const FieldRange& r) {
  return std::string(r.lo_open ? "(" : "[") + end(r.lo, r.lo_field) + ", " + end(r.hi, r.hi_field) +
         (r.hi_open ? ")" : "]");
}

TEST(HapParamsDoc, TableListsEveryFieldWithItsDefaultAndRange) {
  const std::string text = section(readDoc(), "## Parameters (`HapParams`");
  ASSERT_FALSE(text.empty()) << "no parameter section in docs/planner.md";
  const HapParams defaults;
  std::map<std::string, int> seen;
  const std::regex name_re("`([a-z_]+)`"), range_re("([\\[(][^\\])]*[\\])])"),
      number_re("(-?[0-9]+(?:\\.[0-9]+)?(?:e[0-9]+)?)");
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind("| `", 0) != 0) continue;
    const std::vector<std::string> c = cells(line);
    ASSERT_GE(c.size(), 6u) << line;
    const std::vector<std::string> names = all(c[1], name_re);
    const std::vector<std::string> ranges = all(c[4], range_re);
    std::vector<std::string> values;  // the default cell, one piece per name
    {
      std::string d = c[3];
      for (std::size_t at = 0; at <= d.size();) {
        const std::size_t e = std::min(d.find(", ", at), d.size());
        values.push_back(d.substr(at, e - at));
        at = e + 2;
      }
    }
    for (std::size_t i = 0; i < names.size(); ++i) {
      const std::string& name = names[i];
      ++seen[name];
      const ParamField<HapParams>* f = findField(hapFields(), name);
      ASSERT_NE(f, nullptr) << "docs/planner.md lists " << name << ", which HapParams lacks";
      const std::string value = values.size() == names.size() ? values[i] : values[0];
      switch (f->kind) {
        case FieldKind::number:
        case FieldKind::integer: {
          ASSERT_FALSE(ranges.empty()) << name;
          const std::string want = ranges.size() == names.size() ? ranges[i] : ranges[0];
          EXPECT_EQ(want, interval(f->valid)) << name << ": docs/planner.md's range";
          const std::vector<std::string> nums = all(value, number_re);
          ASSERT_FALSE(nums.empty()) << name << ": no default in " << c[3];
          const double doc = std::stod(nums.back()), is = f->value(defaults);
          EXPECT_NEAR(doc, is, 1e-3 * std::max(1.0, std::abs(is)))
              << name << ": docs/planner.md's default";
          break;
        }
        case FieldKind::boolean:
          EXPECT_EQ(value, defaults.*f->boolean ? "true" : "false") << name;
          break;
        case FieldKind::choice: {
          EXPECT_EQ(value, backticked(f->get_choice(defaults))) << name;
          std::string listed = c[4];
          listed.erase(std::remove(listed.begin(), listed.end(), '`'), listed.end());
          EXPECT_EQ(listed, f->choices) << name;
          break;
        }
      }
    }
  }
  for (const ParamField<HapParams>& f : hapFields())
    EXPECT_EQ(seen[f.name], 1) << f.name << ": listed " << seen[f.name]
                               << " times in docs/planner.md's parameter table";
}

TEST(HapParamsDoc, FollowerParagraphNamesEveryField) {
  const std::string doc = readDoc();
  const std::size_t at = doc.find("`FollowerParams`: ");
  ASSERT_NE(at, std::string::npos);
  const std::string text = doc.substr(at, doc.find("\n\n", at) - at);
  for (const ParamField<FollowerParams>& f : followerFields())
    EXPECT_NE(text.find(backticked(f.name)), std::string::npos)
        << f.name << " is missing from docs/planner.md's FollowerParams paragraph";
}

}  // namespace
}  // namespace hapsim::planner
