#include "cli_support.h"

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
#include <utility>

#include <unistd.h>

#include "mjls/core/format.h"

namespace mjls::apps {

namespace {

namespace fs = std::filesystem;

[[noreturn]] void CannotWrite(const std::string& path, const std::string& reason) {
  throw BadInput("cannot write " + path + ": " + reason);
}

// Creates the missing parent directories of `target` one by one, appending
// each one created to `created` (outermost first) so that a failure can
// remove them again.
void CreateParents(const fs::path& target, std::vector<fs::path>* created) {
  std::vector<fs::path> missing;
  std::error_code ec;
  for (fs::path p = target.parent_path(); !p.empty() && !fs::exists(p, ec); p = p.parent_path()) {
    missing.push_back(p);
    if (p == p.parent_path()) break;
  }
  for (auto it = missing.rbegin(); it != missing.rend(); ++it) {
    const bool made = fs::create_directory(*it, ec);
    if (ec) CannotWrite(target.string(), "cannot create directory " + it->string() + " (" + ec.message() + ")");
    if (made) created->push_back(*it);
  }
}

// Writes `content` to a new temporary file beside `target` and returns its
// path. A target that is a directory is refused here, so that the renames of
// WriteFilesAtomically do not fail on it half way.
fs::path Stage(const fs::path& target, const std::string& content) {
  std::error_code ec;
  if (fs::is_directory(target, ec)) CannotWrite(target.string(), "is a directory");
  const fs::path tmp = target.string() + ".tmp." + std::to_string(::getpid());
  std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
  if (!out) CannotWrite(target.string(), std::generic_category().message(errno));
  out << content;
  out.flush();
  if (!out) {
    const int error = errno;
    out.close();
    std::error_code ignored;
    fs::remove(tmp, ignored);
    CannotWrite(target.string(), std::generic_category().message(error));
  }
  return tmp;
}

}  // namespace

void WriteFilesAtomically(const std::vector<std::pair<std::string, std::string>>& files) {
  std::vector<fs::path> created, staged;
  try {
    for (const auto& [path, content] : files) {
      CreateParents(fs::path(path), &created);
      staged.push_back(Stage(fs::path(path), content));
    }
    for (std::size_t k = 0; k < files.size(); ++k) {
      std::error_code ec;
      fs::rename(staged[k], files[k].first, ec);
      if (ec) CannotWrite(files[k].first, ec.message());
    }
  } catch (...) {
    std::error_code ignored;
    for (const auto& tmp : staged) fs::remove(tmp, ignored);
    // Innermost first; a directory that holds anything else stays.
    for (auto it = created.rbegin(); it != created.rend(); ++it) fs::remove(*it, ignored);
    throw;
  }
}

void WriteFileAtomically(const std::string& path, const std::string& content) {
  WriteFilesAtomically({{path, content}});
}

YAML::Node LoadYamlFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw BadInput(path + ": cannot open file");
  try {
    return YAML::Load(in);
  } catch (const YAML::Exception& e) {
    throw BadInput(path + ": not valid YAML (" + e.msg + " at line " +
                   std::to_string(e.mark.line + 1) + ")");
  }
}

std::string JoinKey(const std::string& where, const std::string& key) {
  return where.empty() ? key : where + "." + key;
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
  std::size_t used = 0;
  double value = 0.0;
  try {
    value = std::stod(text, &used);
  } catch (const std::exception&) {
    throw BadInput(where + ": expected a number, got '" + text + "'");
  }
  if (used != text.size()) throw BadInput(where + ": expected a number, got '" + text + "'");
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
    const std::string row_where = where + "[" + std::to_string(r) + "]";
    const YAML::Node row = node[r];
    if (!row.IsSequence() || row.size() == 0)
      throw BadInput(row_where + ": expected a row (a non-empty list of numbers)");
    if (r == 0) {
      cols = row.size();
      M.resize(static_cast<Eigen::Index>(rows), static_cast<Eigen::Index>(cols));
    } else if (row.size() != cols) {
      throw BadInput(row_where + ": expected " + std::to_string(cols) + " entries like row 0, got " +
                     std::to_string(row.size()));
    }
    for (std::size_t c = 0; c < cols; ++c)
      M(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)) =
          ReadDouble(row[c], row_where + "[" + std::to_string(c) + "]");
  }
  return M;
}

Eigen::VectorXd ReadVector(const YAML::Node& node, const std::string& where) {
  if (node.IsScalar()) return Eigen::VectorXd::Constant(1, ReadDouble(node, where));
  if (!node.IsSequence() || node.size() == 0)
    throw BadInput(where + ": expected a non-empty list of numbers");
  Eigen::VectorXd v(static_cast<Eigen::Index>(node.size()));
  for (std::size_t k = 0; k < node.size(); ++k)
    v(static_cast<Eigen::Index>(k)) = ReadDouble(node[k], where + "[" + std::to_string(k) + "]");
  return v;
}

void RejectUnknownKeys(const YAML::Node& node, const std::string& where,
                       const std::vector<std::string>& allowed) {
  if (!node.IsMap()) throw BadInput((where.empty() ? "file" : where) + ": expected a mapping");
  std::set<std::string> seen;
  for (const auto& entry : node) {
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

nlohmann::json ToJson(const Eigen::MatrixXd& M) {
  nlohmann::json rows = nlohmann::json::array();
  for (Eigen::Index r = 0; r < M.rows(); ++r) {
    nlohmann::json row = nlohmann::json::array();
    for (Eigen::Index c = 0; c < M.cols(); ++c) row.push_back(M(r, c));
    rows.push_back(row);
  }
  return rows;
}

nlohmann::json ToJson(const Eigen::VectorXd& v) {
  nlohmann::json list = nlohmann::json::array();
  for (Eigen::Index k = 0; k < v.size(); ++k) list.push_back(v(k));
  return list;
}

std::string DumpJson(const nlohmann::json& j) {
  // nlohmann writes non-finite doubles as null already; indent for humans.
  return j.dump(2) + "\n";
}

}  // namespace mjls::apps
