#pragma once
// Small text helpers the loaders share: file extensions compared case-blind, and library
// messages folded onto the one line an InputError may hold.

#include <cctype>
#include <string>

namespace hapsim::engine {

/// `s` in ASCII lower case.
inline std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

/// `s` on one line: newlines and tabs become spaces, trailing spaces go (assimp's and GDAL's
/// messages can span lines; ours must not).
inline std::string oneLine(std::string s) {
  for (char& c : s)
    if (c == '\n' || c == '\r' || c == '\t') c = ' ';
  while (!s.empty() && s.back() == ' ') s.pop_back();
  return s;
}

}  // namespace hapsim::engine
