// The live map as changes: the map is rebuilt from scratch every period, so its objects get new
// ids each time; this keeps one stable id per physical object (same class, centre within
// kSameObjectM of where it was) and turns each new map into the protocol's delta lines
// (object added / updated / removed, passage added / changed / removed, hazards).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "mapping/survey_mapper.h"

namespace amaius {

class MapDeltas {
 public:
  // The delta lines (JSON, no newline) from the previous map to this one.
  std::vector<std::string> Update(const SurveyMap& map);
  // The current objects, passages and hazards as JSON arrays' contents, for a snapshot.
  std::string ObjectsJson() const;
  std::string PassagesJson() const;
  std::string HazardsJson() const { return hazards_; }

 private:
  struct Known {
    int64_t id;
    ObjectVolume object;
    std::string json;
  };
  struct KnownPassage {
    std::string name;
    std::string verdict;
    double clear_width_m;
    std::string json;
  };
  std::vector<Known> objects_;
  std::vector<KnownPassage> passages_;
  std::string hazards_;
  int64_t next_id_ = 1;
};

}  // namespace amaius
