#include "convert.h"

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "argument_checks.h"
#include "mjls/io/yaml_fields.h"

namespace mjls::python {
namespace {

std::string TypeName(const py::handle& value) { return py::str(py::type::of(value).attr("__name__")); }

// A float as YAML reads it back to the same double: repr() is the shortest exact decimal.
std::string FloatText(double v) {
  if (std::isnan(v)) return ".nan";
  if (std::isinf(v)) return v > 0 ? ".inf" : "-.inf";
  return py::repr(py::float_(v));
}

bool IsNumber(const nlohmann::json& j) { return j.is_number() || j.is_null(); }

// A non-empty list of equal-length, non-empty lists of numbers or nulls, with
// at least one number.
bool IsMatrix(const nlohmann::json& j) {
  if (!j.is_array() || j.empty() || !j.front().is_array() || j.front().empty()) return false;
  bool any_number = false;
  for (const auto& row : j) {
    if (!row.is_array() || row.size() != j.front().size()) return false;
    for (const auto& x : row) {
      if (!IsNumber(x)) return false;
      any_number = any_number || x.is_number();
    }
  }
  return any_number;
}

}  // namespace

bool AsPath(const py::handle& value, std::string* path) {
  if (py::isinstance<py::str>(value)) {
    *path = value.cast<std::string>();
    return true;
  }
  if (py::hasattr(value, "__fspath__")) {
    *path = py::str(value.attr("__fspath__")()).cast<std::string>();
    return true;
  }
  return false;
}

YAML::Node ToYaml(const py::handle& value, const std::string& where) {
  if (value.is_none()) return YAML::Node(YAML::NodeType::Null);
  if (py::isinstance<py::bool_>(value)) return YAML::Node(value.cast<bool>() ? "true" : "false");
  const py::module_ numpy = py::module_::import("numpy");
  if (py::isinstance(value, numpy.attr("ndarray")) || py::isinstance(value, numpy.attr("generic")))
    return ToYaml(value.attr("tolist")(), where);
  if (py::isinstance<py::int_>(value)) return YAML::Node(py::str(value).cast<std::string>());
  if (py::isinstance<py::float_>(value)) return YAML::Node(FloatText(value.cast<double>()));
  if (py::isinstance<py::str>(value)) return YAML::Node(value.cast<std::string>());
  if (py::isinstance<py::dict>(value)) {
    YAML::Node map(YAML::NodeType::Map);
    for (const auto& item : value.cast<py::dict>()) {
      if (!py::isinstance<py::str>(item.first))
        throw std::invalid_argument(where + ": expected string keys, got a key of type " + TypeName(item.first));
      const std::string key = item.first.cast<std::string>();
      map[key] = ToYaml(item.second, where.empty() ? key : where + "." + key);
    }
    return map;
  }
  if (py::isinstance<py::list>(value) || py::isinstance<py::tuple>(value)) {
    YAML::Node seq(YAML::NodeType::Sequence);
    std::size_t i = 0;
    for (const auto& item : value) seq.push_back(ToYaml(item, io::ItemKey(where, i++)));
    return seq;
  }
  throw std::invalid_argument(where + ": expected a dict, list, NumPy array, number or string, got " +
                              TypeName(value));
}

py::object FromJson(const nlohmann::json& j) {
  switch (j.type()) {
    case nlohmann::json::value_t::null:
      return py::none();
    case nlohmann::json::value_t::boolean:
      return py::bool_(j.get<bool>());
    case nlohmann::json::value_t::number_integer:
      return py::int_(j.get<long long>());
    case nlohmann::json::value_t::number_unsigned:
      return py::int_(j.get<unsigned long long>());
    case nlohmann::json::value_t::number_float: {
      const double v = j.get<double>();
      return std::isfinite(v) ? py::object(py::float_(v)) : py::none();  // as DumpJson writes it
    }
    case nlohmann::json::value_t::string:
      return py::str(j.get<std::string>());
    case nlohmann::json::value_t::array: {
      if (IsMatrix(j)) {
        py::array_t<double> M({static_cast<py::ssize_t>(j.size()), static_cast<py::ssize_t>(j.front().size())});
        auto m = M.mutable_unchecked<2>();
        for (std::size_t r = 0; r < j.size(); ++r)
          for (std::size_t c = 0; c < j[r].size(); ++c) {
            const double v = j[r][c].is_null() ? NAN : j[r][c].get<double>();
            m(r, c) = std::isfinite(v) ? v : NAN;
          }
        return std::move(M);
      }
      py::list list;
      for (const auto& x : j) list.append(FromJson(x));
      return std::move(list);
    }
    case nlohmann::json::value_t::object: {
      py::dict dict;
      for (const auto& item : j.items()) dict[py::str(item.key())] = FromJson(item.value());
      return std::move(dict);
    }
    default:
      return py::none();
  }
}

Eigen::MatrixXd ToMatrix(const py::handle& value, const std::string& where) {
  py::array_t<double, py::array::c_style | py::array::forcecast> a;
  try {
    a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(value);
  } catch (const py::error_already_set&) {
  }
  if (!a) {
    PyErr_Clear();
    throw std::invalid_argument(where + ": expected a matrix of numbers (NumPy array or list of rows), got " +
                                TypeName(value));
  }
  // c_style: the buffer is C-contiguous, as MatrixOfBuffer reads it.
  return MatrixOfBuffer(a.data(), static_cast<std::size_t>(a.ndim()), a.shape(), where);
}

std::vector<Eigen::MatrixXd> ToMatrices(const py::handle& value, const std::string& where) {
  if (!(py::isinstance<py::list>(value) || py::isinstance<py::tuple>(value)) || py::len(value) == 0)
    throw std::invalid_argument(where + ": expected a non-empty list of matrices, one per mode");
  std::vector<Eigen::MatrixXd> out;
  for (const auto& item : value) out.push_back(ToMatrix(item, io::ItemKey(where, out.size())));
  return out;
}

py::array_t<double> ToArray(const std::vector<double>& values) {
  py::array_t<double> a(values.size());
  std::copy(values.begin(), values.end(), a.mutable_data());
  return a;
}

std::string LogCsv(const py::dict& columns, const std::string& where) {
  const py::module_ numpy = py::module_::import("numpy");
  std::vector<std::string> names;
  std::vector<std::vector<double>> data;
  for (const char* name : {"t", "mode", "phi_l", "F_s", "omega_l", "tau_h"}) {
    if (!columns.contains(name)) continue;
    py::array_t<double, py::array::c_style | py::array::forcecast> a;
    try {
      a = py::array_t<double, py::array::c_style | py::array::forcecast>(
          numpy.attr("ravel")(numpy.attr("asarray")(columns[name], "float64")));
    } catch (const py::error_already_set&) {
      throw std::invalid_argument(where + ": column " + name + ": expected a vector of numbers");
    }
    names.push_back(name);
    data.emplace_back(a.data(), a.data() + a.size());
  }
  return LogColumnsCsv(names, data, where);  // its check of the columns' lengths
}

}  // namespace mjls::python
