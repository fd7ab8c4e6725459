#include "cli_support.h"
#include "file_formats.h"

namespace mjls::apps {

std::string RenameField(const std::string& why, const std::vector<std::pair<std::string, std::string>>& names,
                        const std::string& otherwise) {
  const std::string field = why.substr(0, why.find(':'));
  for (const auto& [name, shown] : names)
    if (field == name) return shown + why.substr(field.size());
  return otherwise + why;
}

hri::ScenarioDesign DesignOrFail(const hri::Scenario& scenario, bool with_rr) {
  hri::ScenarioDesign d = hri::DesignControllers(scenario, with_rr);
  if (d.lqr.termination == core::Termination::kDiverged)
    throw NumericalFailure("LQR-DMJLS recursion diverged: " + d.lqr.message);
  if (with_rr && d.rr.termination == core::Termination::kDiverged)
    throw NumericalFailure("RR-DMJLS recursion diverged: " + d.rr.message);
  return d;
}


}  // namespace mjls::apps
