// docs/planner.md's parameter table against hapFields(), and its FollowerParams paragraph against
// followerFields(): a field added, renamed, re-ranged or re-defaulted in one and not the other
// fails here.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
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

// The pieces of a cell, by hand rather than with <regex> (GCC 12 under the sanitizers warns
// -Wmaybe-uninitialized inside std::regex, and CI builds with -Werror).

// every `name` of lower-case letters and underscores
std::vector<std::string> backtickedNames(const std::string& s) {
  std::vector<std::string> out;
  for (std::size_t a = s.find('`'); a != std::string::npos;) {
    const std::size_t b = s.find('`', a + 1);
    if (b == std::string::npos) break;
    const std::string n = s.substr(a + 1, b - a - 1);
    const bool word = !n.empty() && std::all_of(n.begin(), n.end(), [](char ch) {
      return (ch >= 'a' && ch <= 'z') || ch == '_';
    });
    if (word) {
      out.push_back(n);
      a = s.find('`', b + 1);
    } else {
      a = b;  // the closing backtick may open the next name
    }
  }
  return out;
}

// every interval: from a '[' or '(' to the first ']' or ')' after it
std::vector<std::string> intervals(const std::string& s) {
  std::vector<std::string> out;
  for (std::size_t a = s.find_first_of("[("); a != std::string::npos;) {
    const std::size_t b = s.find_first_of("])", a + 1);
    if (b == std::string::npos) break;
    out.push_back(s.substr(a, b - a + 1));
    a = s.find_first_of("[(", b + 1);
  }
  return out;
}

// every number: -?digits(.digits)?(e digits)?
std::vector<std::string> numbers(const std::string& s) {
  auto digit = [&](std::size_t i) { return i < s.size() && s[i] >= '0' && s[i] <= '9'; };
  std::vector<std::string> out;
  for (std::size_t i = 0; i < s.size();) {
    std::size_t j = i;
    if (s[j] == '-' && digit(j + 1)) ++j;
    if (!digit(j)) {
      ++i;
      continue;
    }
    while (digit(j)) ++j;
    if (j < s.size() && s[j] == '.' && digit(j + 1)) {
      ++j;
      while (digit(j)) ++j;
    }
    if (j < s.size() && s[j] == 'e' && digit(j + 1)) {
      ++j;
      while (digit(j)) ++j;
    }
    out.push_back(s.substr(i, j - i));
    i = j;
  }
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
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind("| `", 0) != 0) continue;
    const std::vector<std::string> c = cells(line);
    ASSERT_GE(c.size(), 6u) << line;
    const std::vector<std::string> names = backtickedNames(c[1]);
    const std::vector<std::string> ranges = intervals(c[4]);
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
          const std::vector<std::string> nums = numbers(value);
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
