#include "mjls/io/yaml_fields.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <regex>
#include <set>
#include <sstream>
#include <system_error>
#include <cstdlib>
#include <utility>

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/parser.h>

#include "mjls/core/format.h"

namespace mjls::io {

using BadInput = std::invalid_argument;

std::string EscapeControlCharacters(const std::string& text) {
  std::string out;
  for (unsigned char c : text) {
    if (c == '\n') {
      out += "\\n";
    } else if (c == '\t') {
      out += "\\t";
    } else if (c == '\r') {
      out += "\\r";
    } else if (c < 0x20 || c == 0x7f) {
      char buffer[8];
      std::snprintf(buffer, sizeof buffer, "\\x%02x", c);
      out += buffer;
    } else {
      out += static_cast<char>(c);
    }
  }
  return out;
}

namespace {

// Counts the nodes of `node` as a reader sees them (an alias once per use),
// stopping once past the node cap (an alias bomb is refused in O(cap)) or past
// the depth cap (a self-referential alias, `a: &a [*a]`, is a cycle: without the
// depth cap the walk recursed until the stack overflowed).
// Returns false when nested deeper than kMaxYamlDepth.
bool CountNodes(const YAML::Node& node, int depth, long long* count) {
  if (depth > kMaxYamlDepth) return false;
  if (++*count > kMaxYamlNodes) return true;
  if (node.IsSequence()) {
    for (const auto& child : node) {
      if (!CountNodes(child, depth + 1, count)) return false;
      if (*count > kMaxYamlNodes) return true;
    }
  } else if (node.IsMap()) {
    for (const auto& entry : node) {
      if (!CountNodes(entry.first, depth + 1, count) || !CountNodes(entry.second, depth + 1, count)) return false;
      if (*count > kMaxYamlNodes) return true;
    }
  }
  return true;
}

// Counts documents; ignores their content.
class DocumentCounter : public YAML::EventHandler {
 public:
  void OnDocumentStart(const YAML::Mark&) override {}
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
  void OnAlias(const YAML::Mark&, YAML::anchor_t) override {}
  void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t, const std::string&) override {}
  void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
  void OnMapEnd() override {}
};

}  // namespace

YAML::Node LoadYamlText(const std::string& text, const std::string& name) {
  YAML::Node root;
  int documents = 0;
  try {
    root = YAML::Load(text);
    // Not YAML::LoadAll: yaml-cpp 0.7's loop never ends on some malformed
    // flow text (e.g. a line ", [1]]"), handing out empty documents forever.
    std::istringstream stream(text);
    YAML::Parser parser(stream);
    DocumentCounter counter;
    while (documents < 2 && parser.HandleNextDocument(counter)) ++documents;
  } catch (const YAML::Exception& e) {
    throw BadInput(name + ": not valid YAML (" + e.msg + " at line " + std::to_string(e.mark.line + 1) + ")");
  }
  if (documents > 1)
    throw BadInput(name + ": expected one YAML document, got more (a second '---', or text after the end of the first)");
  long long count = 0;
  if (!CountNodes(root, 0, &count))
    throw BadInput(name + ": nested deeper than " + std::to_string(kMaxYamlDepth) +
                   " levels (or an alias that refers to itself, e.g. `a: &a [*a]`)");
  if (count > kMaxYamlNodes)
    throw BadInput(name + ": more than " + std::to_string(kMaxYamlNodes) +
                   " YAML nodes once anchors and aliases are expanded (limit of mjls)");
  return root;
}

namespace {

BadInput TooLarge(const std::string& path, std::uint64_t limit, const std::string& what) {
  return BadInput(path + ": larger than the limit of mjls for a " + what + ", " + std::to_string(limit) +
                  " bytes (" + std::to_string(limit >> 20) + " MiB)");
}

}  // namespace

bool CheckInputFileSize(const std::string& path, std::uint64_t limit, const std::string& what) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw BadInput(path + ": is a directory, expected a " + what);
  if (!std::filesystem::is_regular_file(path, ec)) return false;
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (!ec && size > limit) throw TooLarge(path, limit, what);  // refused before a byte is read
  return true;
}

void RefuseBinaryBlock(const std::string& path, const std::string& block, const std::string& what) {
  const std::size_t nul = block.find('\0');
  if (nul == std::string::npos) return;
  const auto line = 1 + std::count(block.begin(), block.begin() + static_cast<std::ptrdiff_t>(nul), '\n');
  throw BadInput(path + ":" + std::to_string(line) + ": a NUL byte (a binary file, not a text " + what + ")");
}

void RefuseBinaryFile(const std::string& path, const std::string& what) {
  std::ifstream in(path, std::ios::binary);
  std::string block(kTextProbeBytes, '\0');
  in.read(&block[0], static_cast<std::streamsize>(block.size()));
  block.resize(static_cast<std::size_t>(in.gcount()));
  RefuseBinaryBlock(path, block, what);
}

std::string ReadInputFile(const std::string& path, std::uint64_t limit, const std::string& what,
                          bool text_only) {
  const auto too_large = [&] { return TooLarge(path, limit, what); };
  (void)CheckInputFileSize(path, limit, what);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw BadInput(path + ": cannot open file (" + std::generic_category().message(errno) + ")");
  std::string text;
  char buffer[kTextProbeBytes];
  while (in.read(buffer, sizeof buffer) || in.gcount() > 0) {  // a device or pipe has no size: read up to the limit
    text.append(buffer, static_cast<std::size_t>(in.gcount()));
    if (text_only && text.size() == static_cast<std::size_t>(in.gcount())) RefuseBinaryBlock(path, text, what);
    if (text.size() > limit) throw too_large();
  }
  if (in.bad()) throw BadInput(path + ": cannot read file");
  return text;
}

YAML::Node LoadYamlFile(const std::string& path) {
  return LoadYamlText(ReadInputFile(path, kMaxYamlFileBytes, "YAML file"), path);
}

std::string JoinKey(const std::string& where, const std::string& key) {
  return where.empty() ? key : where + "." + key;
}

std::string ItemKey(const std::string& where, std::size_t index) {
  return where + "[" + std::to_string(index + 1) + "]";
}

YAML::Node Require(const YAML::Node& node, const std::string& where, const std::string& key) {
  if (!node.IsMap()) throw BadInput((where.empty() ? "file" : where) + ": expected a mapping");
  YAML::Node child = node[key];
  if (!child) throw BadInput(JoinKey(where, key) + ": missing required key");
  return child;
}

double ParseNumber(const std::string& text, const std::string& where) {
  // YAML 1.2 spellings of infinity and NaN; yaml-cpp accepts some, not all.
  if (text == ".inf" || text == ".Inf" || text == ".INF" || text == "+.inf" || text == "inf")
    return std::numeric_limits<double>::infinity();
  if (text == "-.inf" || text == "-.Inf" || text == "-.INF" || text == "-inf")
    return -std::numeric_limits<double>::infinity();
  // strtod, not stod: a subnormal (1e-310) is a number; an overflow (1e400) is refused.
  const char* begin = text.c_str();
  char* end = nullptr;
  errno = 0;
  const double value = std::strtod(begin, &end);
  if (text.empty() || end != begin + text.size() || std::isspace(static_cast<unsigned char>(text[0])))
    throw BadInput(where + ": expected a number, got '" + text + "'");
  if (errno == ERANGE && std::isinf(value))
    throw BadInput(where + ": " + text + " is beyond the range of a double (about 1.8e308)");
  if (std::isnan(value)) throw BadInput(where + ": expected a number, got NaN");
  return value;
}

double ReadDouble(const YAML::Node& node, const std::string& where) {
  if (!node.IsScalar()) throw BadInput(where + ": expected a number");
  return ParseNumber(node.Scalar(), where);
}

std::vector<std::string> SplitList(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    item.erase(0, item.find_first_not_of(" \t"));
    item.erase(item.find_last_not_of(" \t") + 1);
    if (!item.empty()) out.push_back(item);
  }
  return out;
}

std::vector<double> ParseNumberList(const std::string& text, const std::string& where) {
  std::vector<double> out;
  for (const auto& item : SplitList(text)) out.push_back(ParseNumber(item, where));
  if (out.empty()) throw BadInput(where + ": expected a comma-separated list of numbers, got '" + text + "'");
  return out;
}

std::uint64_t ReadSeed(const YAML::Node& node, const std::string& where) {
  if (!node.IsScalar()) throw BadInput(where + ": expected an integer >= 0");
  const std::string text = node.Scalar();
  if (text.empty() || text.find_first_not_of("0123456789") != std::string::npos)
    throw BadInput(where + ": expected an integer >= 0, got " + text);
  try {
    return std::stoull(text);
  } catch (const std::exception&) {
    throw BadInput(where + ": expected an integer < 2^64, got " + text);
  }
}
bool ReadBool(const YAML::Node& node, const std::string& where) {
  if (!node.IsScalar()) throw BadInput(where + ": expected true or false");
  const std::string t = node.Scalar();
  if (t == "true" || t == "True" || t == "yes" || t == "on") return true;
  if (t == "false" || t == "False" || t == "no" || t == "off") return false;
  throw BadInput(where + ": expected true or false, got " + t);
}

int ReadInt(const YAML::Node& node, const std::string& where) {
  const double value = ReadDouble(node, where);
  if (!std::isfinite(value) || value != std::floor(value) || std::abs(value) > 2e9)
    throw BadInput(where + ": expected an integer, got " + node.Scalar());
  return static_cast<int>(value);
}

std::string ReadString(const YAML::Node& node, const std::string& where) {
  if (!node.IsScalar()) throw BadInput(where + ": expected a string");
  return node.Scalar();
}

Eigen::MatrixXd ReadMatrix(const YAML::Node& node, const std::string& where) {
  if (node.IsScalar()) return Eigen::MatrixXd::Constant(1, 1, ReadDouble(node, where));
  if (!node.IsSequence() || node.size() == 0)
    throw BadInput(where + ": expected a matrix as a non-empty list of rows");
  const bool flat = node[0].IsScalar();
  if (flat) {
    const Eigen::VectorXd row = ReadVector(node, where);
    return row.transpose();
  }
  const std::size_t rows = node.size();
  std::size_t cols = 0;
  Eigen::MatrixXd M;
  for (std::size_t r = 0; r < rows; ++r) {
    const std::string row_where = ItemKey(where, r);
    const YAML::Node row = node[r];
    if (!row.IsSequence() || row.size() == 0)
      throw BadInput(row_where + ": expected a row (a non-empty list of numbers)");
    if (r == 0) {
      cols = row.size();
      M.resize(static_cast<Eigen::Index>(rows), static_cast<Eigen::Index>(cols));
    } else if (row.size() != cols) {
      throw BadInput(row_where + ": expected " + std::to_string(cols) + " entries like row 1, got " +
                     std::to_string(row.size()));
    }
    for (std::size_t c = 0; c < cols; ++c)
      M(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)) =
          ReadDouble(row[c], ItemKey(row_where, c));
  }
  return M;
}

Eigen::VectorXd ReadVector(const YAML::Node& node, const std::string& where) {
  if (node.IsScalar()) return Eigen::VectorXd::Constant(1, ReadDouble(node, where));
  if (!node.IsSequence() || node.size() == 0)
    throw BadInput(where + ": expected a non-empty list of numbers");
  Eigen::VectorXd v(static_cast<Eigen::Index>(node.size()));
  for (std::size_t k = 0; k < node.size(); ++k)
    v(static_cast<Eigen::Index>(k)) = ReadDouble(node[k], ItemKey(where, k));
  return v;
}

void RejectUnknownKeys(const YAML::Node& node, const std::string& where,
                       const std::vector<std::string>& allowed) {
  if (!node.IsMap()) throw BadInput((where.empty() ? "file" : where) + ": expected a mapping");
  std::set<std::string> seen;
  for (const auto& entry : node) {
    if (!entry.first.IsScalar())
      throw BadInput((where.empty() ? "" : where + ": ") + "line " + std::to_string(entry.first.Mark().line + 1) +
                     ": expected a key name, got a " + (entry.first.IsSequence() ? "sequence" : "mapping"));
    const std::string key = entry.first.as<std::string>();
    // yaml-cpp keeps both entries of a repeated key and lookups see the first:
    // refuse it rather than silently ignore the second value.
    if (!seen.insert(key).second) throw BadInput(JoinKey(where, key) + ": duplicate key");
    bool known = false;
    for (const auto& a : allowed) known = known || a == key;
    if (!known) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      throw BadInput(JoinKey(where, key) + ": unknown key (expected one of: " + list + ")");
    }
  }
}

void EmitMatrix(YAML::Emitter& out, const Eigen::MatrixXd& M) {
  out << YAML::DoublePrecision(17) << YAML::Flow << YAML::BeginSeq;
  for (Eigen::Index r = 0; r < M.rows(); ++r) {
    out << YAML::Flow << YAML::BeginSeq;
    for (Eigen::Index c = 0; c < M.cols(); ++c) out << M(r, c);
    out << YAML::EndSeq;
  }
  out << YAML::EndSeq;
}

std::string ShortestDecimals(const std::string& text) {
  static const std::regex number(R"((^|[\s\[,{:])(-?[0-9]+\.[0-9]+(e[-+]?[0-9]+)?|-?[0-9]+e[-+]?[0-9]+)(?=$|[\s\],}]))");
  std::string out;
  auto begin = std::sregex_iterator(text.begin(), text.end(), number);
  std::size_t last = 0;
  for (auto it = begin; it != std::sregex_iterator(); ++it) {
    const std::smatch& m = *it;
    const std::size_t start = static_cast<std::size_t>(m.position(2));
    out += text.substr(last, start - last);
    out += core::FormatNumber(std::strtod(m.str(2).c_str(), nullptr));
    last = start + m.length(2);
  }
  out += text.substr(last);
  return out;
}

std::string InScenario(const std::string& label, const std::string& message) {
  return message.rfind("robustness.", 0) == 0 ? label + ": " + message : message;
}

}  // namespace mjls::io
