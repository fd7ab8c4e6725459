#include "cli_support.h"

namespace mjls::apps {

std::string RenameField(const std::string& why, const std::vector<std::pair<std::string, std::string>>& names,
                        const std::string& otherwise) {
  const std::string field = why.substr(0, why.find(':'));
  for (const auto& [name, shown] : names)
    if (field == name) return shown + why.substr(field.size());
  return otherwise + why;
}

void ParseGrid(const std::string& text, int grid[2]) {
  const std::string error = "--grid: expected two integers >= 1 as nK,nB, got '" + text + "'";
  const auto comma = text.find(',');
  if (comma == std::string::npos) throw BadInput(error);
  for (int k = 0; k < 2; ++k) {
    const std::string part = k == 0 ? text.substr(0, comma) : text.substr(comma + 1);
    if (part.empty() || part.find_first_not_of("0123456789") != std::string::npos || part.size() > 6)
      throw BadInput(error);
    grid[k] = std::stoi(part);
    if (grid[k] < 1) throw BadInput(error);
  }
}

}  // namespace mjls::apps
