#include "planner/hap_planner.h"

#include <utility>

namespace hapsim::planner {

HapPlanner::HapPlanner(std::string name, const HapParams& params, bool history_graph)
    : name_(std::move(name)), hap_(params) {
  hap_.setHistoryGraph(history_graph);
}

}  // namespace hapsim::planner
