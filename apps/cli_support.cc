#include "cli_support.h"

namespace mjls::apps {

std::string RenameField(const std::string& why, const std::vector<std::pair<std::string, std::string>>& names,
                        const std::string& otherwise) {
  const std::string field = why.substr(0, why.find(':'));
  for (const auto& [name, shown] : names)
    if (field == name) return shown + why.substr(field.size());
  return otherwise + why;
}

}  // namespace mjls::apps
