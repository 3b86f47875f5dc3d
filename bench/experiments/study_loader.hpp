#pragma once
// Reads and checks a study description (protobuf text format, study.proto).
#include <stdexcept>
#include <string>

#include "study.pb.h"

namespace bigha::experiments {

class StudyError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct LoadedStudy {
  Study study;
  std::string folder;  // the study file's folder: problem files are relative to it
  std::string problem_path(const System& s) const;  // the system's problem file, resolved
};

// Parses `path`; errors name the file, line and column, or the field that is wrong.
LoadedStudy load_study(const std::string& path);

// The LCR of a Bi-IGHA* planner on a system: the base LCR scaled so its volume is
// lcr_volume_scale times the base volume (each dimension times scale^(1/dim)). Empty when the system
// gives no base LCR (the planner's default).
std::vector<double> scaled_lcr(const System& system, const Planner& planner);

// Planners whose result depends on the near-meet rule: Bi-IGHA*, and backward IGHA*, which joins the
// exact start from its tree the same way (a connection in exact mode, a bridge in paper mode).
bool uses_near_meet(PlannerKind kind);
// The near-meet mode a result line names: "exact" or "paper", "none" for the planners it does not touch.
std::string near_meet_label(const Planner& planner);

}  // namespace bigha::experiments
