#include "daemon/map_deltas.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>

#include "core/flat_json.h"
#include "mapping/map_exports.h"

namespace amaius {
namespace {

bool Moved(const ObjectVolume& a, const ObjectVolume& b) {
  return (a.box.centre_m - b.box.centre_m).norm() > 0.01 ||
         (a.box.size_m - b.box.size_m).norm() > 0.01 ||
         std::abs(a.box.yaw_rad - b.box.yaw_rad) > 0.01 || a.appearances != b.appearances ||
         std::abs(a.confidence - b.confidence) > 0.01;
}

}  // namespace

std::vector<std::string> MapDeltas::Update(const SurveyMap& map) {
  std::vector<std::string> lines;
  std::vector<Known> next;
  std::vector<bool> matched(objects_.size(), false);
  for (const ObjectVolume& object : map.objects().objects) {
    size_t best = objects_.size();
    double best_m = kSameObjectM;
    for (size_t i = 0; i < objects_.size(); ++i) {
      if (matched[i] || objects_[i].object.class_name != object.class_name) continue;
      const double d = (objects_[i].object.box.centre_m - object.box.centre_m).norm();
      if (d < best_m) {
        best_m = d;
        best = i;
      }
    }
    const bool known = best < objects_.size();
    const int64_t id = known ? objects_[best].id : next_id_++;
    const std::string json = ObjectJson(object, id);
    if (!known) {
      lines.push_back(fmt::format(R"({{"type": "object", "op": "added", "object": {}}})", json));
    } else {
      matched[best] = true;
      if (Moved(objects_[best].object, object)) {
        lines.push_back(
            fmt::format(R"({{"type": "object", "op": "updated", "object": {}}})", json));
      }
    }
    next.push_back({id, object, json});
  }
  for (size_t i = 0; i < objects_.size(); ++i) {
    if (!matched[i])
      lines.push_back(
          fmt::format(R"({{"type": "object", "op": "removed", "id": {}}})", objects_[i].id));
  }
  objects_ = std::move(next);

  std::vector<KnownPassage> passages;
  for (const PassageReport& p : map.access.passages) {
    const std::string verdict = p.verdicts.empty() ? "" : VerdictName(p.verdicts.front().verdict);
    KnownPassage now{p.name, verdict, p.clear_width_m, PassageJson(p)};
    const auto before = std::find_if(passages_.begin(), passages_.end(),
                                     [&](const KnownPassage& k) { return k.name == p.name; });
    if (before == passages_.end()) {
      lines.push_back(
          fmt::format(R"({{"type": "passage", "op": "added", "passage": {}}})", now.json));
    } else if (before->verdict != verdict ||
               std::abs(before->clear_width_m - p.clear_width_m) > 0.01) {
      lines.push_back(
          fmt::format(R"({{"type": "passage", "op": "changed", "was": "{}", "passage": {}}})",
                      before->verdict, now.json));
    }
    passages.push_back(std::move(now));
  }
  for (const KnownPassage& p : passages_) {
    const bool kept = std::any_of(passages.begin(), passages.end(),
                                  [&](const KnownPassage& k) { return k.name == p.name; });
    if (!kept)
      lines.push_back(
          fmt::format(R"({{"type": "passage", "op": "removed", "name": {}}})", JsonString(p.name)));
  }
  passages_ = std::move(passages);

  std::vector<std::string> hazards;
  for (const Hazard& h : map.access.hazards) hazards.push_back(HazardJson(h));
  const std::string joined = fmt::format("{}", fmt::join(hazards, ", "));
  if (joined != hazards_) {
    hazards_ = joined;
    lines.push_back(fmt::format(R"({{"type": "hazards", "hazards": [{}]}})", hazards_));
  }
  return lines;
}

std::string MapDeltas::ObjectsJson() const {
  std::vector<std::string> parts;
  for (const Known& k : objects_) parts.push_back(k.json);
  return fmt::format("{}", fmt::join(parts, ", "));
}

std::string MapDeltas::PassagesJson() const {
  std::vector<std::string> parts;
  for (const KnownPassage& p : passages_) parts.push_back(p.json);
  return fmt::format("{}", fmt::join(parts, ", "));
}

}  // namespace amaius
