#include "core/draw_list.h"

namespace hapsim {
namespace {
template <class T>
void appendAll(std::vector<T>& to, const std::vector<T>& from) {
  to.insert(to.end(), from.begin(), from.end());
}
}  // namespace

void DrawList::clear() {
  lines.clear();
  polylines.clear();
  points.clear();
  discs.clear();
  texts.clear();
}

void DrawList::append(const DrawList& o) {
  appendAll(lines, o.lines);
  appendAll(polylines, o.polylines);
  appendAll(points, o.points);
  appendAll(discs, o.discs);
  appendAll(texts, o.texts);
}

}  // namespace hapsim
