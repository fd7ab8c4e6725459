#include "cli_support.h"

#include <algorithm>
#include <cctype>

namespace mjls::apps {

std::string RenameField(const std::string& why, const std::vector<std::pair<std::string, std::string>>& names,
                        const std::string& otherwise) {
  const std::string field = why.substr(0, why.find(':'));
  for (const auto& [name, shown] : names)
    if (field == name) return shown + why.substr(field.size());
  return otherwise + why;
}

std::string FlagNames(const std::string& message, const std::vector<std::string>& options) {
  const std::size_t head = std::min(message.find(':'), message.size());
  auto word = [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.' || c == '-'; };
  std::string out;
  for (std::size_t i = 0; i < head;) {
    if (i == 0 || !word(message[i - 1])) {
      bool renamed = false;
      for (const std::string& entry : options) {
        const std::size_t equals = entry.find('=');
        const std::string option = entry.substr(0, equals);
        const std::size_t end = i + option.size();
        if (end > head || message.compare(i, option.size(), option) != 0 || (end < message.size() && word(message[end])))
          continue;
        std::string flag = "--" + (equals == std::string::npos ? option : entry.substr(equals + 1));
        std::replace(flag.begin(), flag.end(), '_', '-');
        out += flag;
        i = end;
        renamed = true;
        break;
      }
      if (renamed) continue;
    }
    out += message[i++];
  }
  return out + message.substr(head);
}

}  // namespace mjls::apps
