#pragma once

// MAT files in tests: writing variables with matio, and checking that a MAT
// file written by `--mat` holds what the JSON holds, by the documented rules
// of io/include/mjls/io/mat_file.h (an independent reading of that list, not the writer).

#include <cmath>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <matio.h>
#include <nlohmann/json.hpp>

#include "file_formats.h"
#include "mat_handles.h"

namespace mjls::test {

using MatFilePtr = io::MatPtr;
using MatVarPtr = io::VarPtr;

/// A numeric variable of `rows`×`cols` elements of type T (matio copies the data).
template <typename T>
MatVarPtr NumericVar(const std::string& name, matio_classes c, matio_types t, std::size_t rows,
                     std::size_t cols, const std::vector<T>& data, int flags = 0) {
  std::size_t dims[2] = {rows, cols};
  return MatVarPtr(Mat_VarCreate(name.c_str(), c, t, 2, dims, const_cast<T*>(data.data()), flags));
}

inline MatVarPtr DoubleVar(const std::string& name, std::size_t rows, std::size_t cols, const std::vector<double>& v) {
  return NumericVar(name, MAT_C_DOUBLE, MAT_T_DOUBLE, rows, cols, v);
}

/// Writes `vars` to `path` (v5 or v7.3; zlib-compressed is MATLAB's v7); returns false if matio could not.
inline bool WriteMat(const std::string& path, mat_ft version, const std::vector<MatVarPtr>& vars,
                     matio_compression compression = MAT_COMPRESSION_NONE) {
  MatFilePtr mat(Mat_CreateVer(path.c_str(), nullptr, version));
  if (!mat) return false;
  for (const auto& v : vars)
    if (!v || Mat_VarWrite(mat.get(), v.get(), compression) != 0) return false;
  return true;
}

inline std::string Utf8(const char16_t* units, std::size_t n) {
  std::string out;
  for (std::size_t i = 0; i < n; ++i) {
    char32_t cp = units[i];
    if (cp >= 0xD800 && cp < 0xDC00 && i + 1 < n) cp = 0x10000 + ((cp - 0xD800) << 10) + (units[++i] - 0xDC00);
    if (cp < 0x80) {
      out += static_cast<char>(cp);
    } else if (cp < 0x800) {
      out += static_cast<char>(0xC0 | (cp >> 6));
      out += static_cast<char>(0x80 | (cp & 0x3F));
    } else if (cp < 0x10000) {
      out += static_cast<char>(0xE0 | (cp >> 12));
      out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
      out += static_cast<char>(0x80 | (cp & 0x3F));
    } else {
      out += static_cast<char>(0xF0 | (cp >> 18));
      out += static_cast<char>(0x80 | ((cp >> 12) & 0x3F));
      out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
      out += static_cast<char>(0x80 | (cp & 0x3F));
    }
  }
  return out;
}

namespace internal {

inline bool Dims(const matvar_t& v, std::size_t rows, std::size_t cols) {
  return v.rank == 2 && v.dims[0] == rows && v.dims[1] == cols;
}
inline double At(const matvar_t& v, std::size_t k) { return static_cast<const double*>(v.data)[k]; }
// JSON number (or null, a non-finite number) against a double of the file.
inline bool SameNumber(const nlohmann::json& j, double x) {
  return j.is_null() ? !std::isfinite(x) : j.get<double>() == x || (std::isnan(x) && std::isnan(j.get<double>()));
}
inline bool IsNum(const nlohmann::json& x) { return x.is_number() || x.is_null(); }

}  // namespace internal

/// Fails (naming `where`) unless `v` is `j` converted by the rules of
/// io/include/mjls/io/mat_file.h (MatFileBytes).
inline ::testing::AssertionResult MatMatchesJson(const matvar_t* v, const nlohmann::json& j, const std::string& where) {
  using internal::At;
  using internal::Dims;
  using internal::IsNum;
  using internal::SameNumber;
  const auto fail = [&](const std::string& why) {
    return ::testing::AssertionFailure() << where << ": " << why << " (JSON " << j.dump().substr(0, 200) << ")";
  };
  if (v == nullptr) return fail("missing");
  const auto all = [&](auto pred) { return std::all_of(j.begin(), j.end(), pred); };
  if (j.is_object() || (j.is_array() && !j.empty() && all([&](const nlohmann::json& x) {
                          if (!x.is_object() || x.size() != j[0].size()) return false;
                          auto a = x.begin(), b = j[0].begin();
                          for (; a != x.end(); ++a, ++b)
                            if (a.key() != b.key()) return false;
                          return true;
                        }))) {
    const bool single = j.is_object();
    const std::size_t n = single ? 1 : j.size();
    if (v->class_type != MAT_C_STRUCT || !Dims(*v, n, 1)) return fail("expected a " + std::to_string(n) + "x1 struct");
    const nlohmann::json& first = single ? j : j[0];
    if (Mat_VarGetNumberOfFields(const_cast<matvar_t*>(v)) != first.size()) return fail("wrong number of fields");
    for (std::size_t i = 0; i < n; ++i) {
      const nlohmann::json& o = single ? j : j[i];
      for (const auto& item : o.items()) {
        const std::string field = io::MatlabName(item.key());
        const matvar_t* f = Mat_VarGetStructFieldByName(const_cast<matvar_t*>(v), field.c_str(), i);
        auto r = MatMatchesJson(f, item.value(), where + "(" + std::to_string(i + 1) + ")." + field);
        if (!r) return r;
      }
    }
    return ::testing::AssertionSuccess();
  }
  if (j.is_boolean()) {
    if (v->class_type != MAT_C_UINT8 || !v->isLogical || !Dims(*v, 1, 1)) return fail("expected a 1x1 logical");
    return static_cast<const std::uint8_t*>(v->data)[0] == (j.get<bool>() ? 1 : 0) ? ::testing::AssertionSuccess()
                                                                                   : fail("wrong logical value");
  }
  if (j.is_string()) {
    const std::string s = j.get<std::string>();
    if (v->class_type != MAT_C_CHAR) return fail("expected char");
    if (s.empty()) return Dims(*v, 0, 0) ? ::testing::AssertionSuccess() : fail("expected a 0x0 char");
    if (v->rank != 2 || v->dims[0] != 1 || v->data_size != 2) return fail("expected a char row of UTF-16 units");
    return Utf8(static_cast<const char16_t*>(v->data), v->dims[1]) == s ? ::testing::AssertionSuccess()
                                                                        : fail("wrong text");
  }
  if (IsNum(j)) {
    if (v->class_type != MAT_C_DOUBLE || !Dims(*v, 1, 1)) return fail("expected a 1x1 double");
    return SameNumber(j, At(*v, 0)) ? ::testing::AssertionSuccess() : fail("wrong value " + std::to_string(At(*v, 0)));
  }
  // Arrays other than struct arrays.
  const std::size_t n = j.size();
  if (n == 0) return v->class_type == MAT_C_DOUBLE && Dims(*v, 0, 0) ? ::testing::AssertionSuccess() : fail("expected 0x0 double");
  if (all(IsNum)) {
    if (v->class_type != MAT_C_DOUBLE || !Dims(*v, n, 1)) return fail("expected an Nx1 double");
    for (std::size_t k = 0; k < n; ++k)
      if (!SameNumber(j[k], At(*v, k))) return fail("element " + std::to_string(k + 1) + " differs");
    return ::testing::AssertionSuccess();
  }
  if (all([](const nlohmann::json& x) { return x.is_boolean(); })) {
    if (v->class_type != MAT_C_UINT8 || !v->isLogical || !Dims(*v, n, 1)) return fail("expected an Nx1 logical");
    for (std::size_t k = 0; k < n; ++k)
      if (static_cast<const std::uint8_t*>(v->data)[k] != (j[k].get<bool>() ? 1 : 0)) return fail("logical differs");
    return ::testing::AssertionSuccess();
  }
  const std::size_t cols = j[0].is_array() ? j[0].size() : 0;
  if (cols > 0 && all([&](const nlohmann::json& r) { return r.is_array() && r.size() == cols && std::all_of(r.begin(), r.end(), IsNum); })) {
    if (v->class_type != MAT_C_DOUBLE || !Dims(*v, n, cols)) return fail("expected an NxL double matrix");
    for (std::size_t r = 0; r < n; ++r)
      for (std::size_t c = 0; c < cols; ++c)
        if (!SameNumber(j[r][c], At(*v, r + c * n))) return fail("entry (" + std::to_string(r + 1) + "," + std::to_string(c + 1) + ") differs");
    return ::testing::AssertionSuccess();
  }
  if (v->class_type != MAT_C_CELL || !Dims(*v, n, 1)) return fail("expected an Nx1 cell");
  for (std::size_t k = 0; k < n; ++k) {
    auto r = MatMatchesJson(Mat_VarGetCell(const_cast<matvar_t*>(v), static_cast<int>(k)), j[k],
                            where + "{" + std::to_string(k + 1) + "}");
    if (!r) return r;
  }
  return ::testing::AssertionSuccess();
}

/// Fails unless the MAT file `path` holds exactly one variable per key of the
/// JSON object `j`, each matching it.
inline ::testing::AssertionResult MatFileMatchesJson(const std::string& path, const nlohmann::json& j) {
  MatFilePtr mat(Mat_Open(path.c_str(), MAT_ACC_RDONLY));
  if (!mat) return ::testing::AssertionFailure() << path << ": matio cannot open it";
  std::size_t count = 0;
  Mat_GetDir(mat.get(), &count);
  if (count != j.size())
    return ::testing::AssertionFailure() << path << ": " << count << " variables, the JSON has " << j.size() << " keys";
  for (const auto& item : j.items()) {
    const std::string name = io::MatlabName(item.key());
    MatVarPtr v(Mat_VarRead(mat.get(), name.c_str()));
    auto r = MatMatchesJson(v.get(), item.value(), name);
    if (!r) return r;
  }
  return ::testing::AssertionSuccess();
}

}  // namespace mjls::test
