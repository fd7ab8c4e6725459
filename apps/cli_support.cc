#include "cli_support.h"

#include <algorithm>
#include <cctype>

namespace mjls::apps {

std::string FlagNames(const std::string& message, const std::vector<std::string>& options) {
  const std::size_t head = std::min(message.find(':'), message.size());
  auto word = [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.' || c == '-'; };
  auto path = [&](char c) { return word(c) || c == '/'; };
  // The flag of a listed option (entries "option" or "option=flag"), or "".
  auto flag_of = [&](const std::string& name) -> std::string {
    for (const std::string& entry : options) {
      const std::size_t equals = entry.find('=');
      if (entry.compare(0, equals, name) != 0 || name.size() != std::min(equals, entry.size())) continue;
      std::string flag = "--" + (equals == std::string::npos ? name : entry.substr(equals + 1));
      std::replace(flag.begin(), flag.end(), '_', '-');
      return flag;
    }
    return "";
  };
  // Each token of word characters and '/' before the colon: renamed part by part when every
  // '/'-separated part is a listed option ("f_min/f_max"), else kept (a path: "gains/a.json").
  std::string out;
  for (std::size_t i = 0; i < head;) {
    if (!path(message[i])) {
      out += message[i++];
      continue;
    }
    std::size_t end = i;
    while (end < head && path(message[end])) ++end;
    const std::string token = message.substr(i, end - i);
    std::string renamed;
    bool all = true;
    for (std::size_t a = 0; a <= token.size() && all;) {
      const std::size_t b = std::min(token.find('/', a), token.size());
      const std::string flag = flag_of(token.substr(a, b - a));
      all = !flag.empty();
      renamed += (a > 0 ? "/" : "") + flag;
      a = b + 1;
    }
    out += all ? renamed : token;
    i = end;
  }
  return out + message.substr(head);
}

}  // namespace mjls::apps
