// io/include/mjls/io/mat_file.h: logs read from MAT files (v5, v7.3) through
// the CSV validation, and results written as MATLAB variables by the
// documented rules (through apps::MatFileBytes, the CLI's staging).

#include "mjls/io/mat_file.h"

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <unistd.h>
#include <utility>
#include <vector>

#include <gtest/gtest.h>
#include <matio.h>
#include <nlohmann/json.hpp>

#include "mat_test_utils.h"
#include "matio_library.h"
#include "output_files.h"
#include "test_utils.h"

namespace mjls::io {
namespace {

namespace fs = std::filesystem;
namespace id = mjls::identification;
using test::DoubleVar;
using test::MatVarPtr;
using test::NumericVar;
using test::WriteMat;

class MatFile : public mjls::test::TempDirTest {
 protected:
  MatFile() : TempDirTest("mat") {}
};

// A 4-sample log: t, mode, phi_l, F_s, omega_l as in the CSV below.
const char kCsv[] = "t,mode,phi_l,F_s,omega_l\n0,1,0.5,10,1\n0.002,1,0.25,-3,2\n0.004,2,0.125,7.5,3\n0.006,2,-1,0,4\n";

std::vector<MatVarPtr> LogVars(bool rows) {
  const std::size_t r = rows ? 1 : 4, c = rows ? 4 : 1;
  std::vector<MatVarPtr> vars;
  vars.push_back(DoubleVar("t", r, c, {0, 0.002, 0.004, 0.006}));
  vars.push_back(NumericVar<std::int32_t>("mode", MAT_C_INT32, MAT_T_INT32, c, r, {1, 1, 2, 2}));  // the other shape
  vars.push_back(DoubleVar("phi_l", r, c, {0.5, 0.25, 0.125, -1}));
  vars.push_back(NumericVar<float>("F_s", MAT_C_SINGLE, MAT_T_SINGLE, r, c, {10, -3, 7.5, 0}));
  vars.push_back(NumericVar<std::int16_t>("omega_l", MAT_C_INT16, MAT_T_INT16, r, c, {1, 2, 3, 4}));
  vars.push_back(DoubleVar("notes", 2, 2, {1, 2, 3, 4}));  // other variables are ignored
  return vars;
}

TEST_F(MatFile, LogInV5AndV73RowsOrColumnsEqualsTheCsv) {
  std::istringstream in(kCsv);
  const id::ExperimentLog csv = id::ParseLogCsv(in, "log.csv");
  for (const mat_ft version : {MAT_FT_MAT5, MAT_FT_MAT73}) {
    for (const bool rows : {false, true}) {
      const std::string path = Path("log.mat");
      ASSERT_TRUE(WriteMat(path, version, LogVars(rows)));
      const id::ExperimentLog log = ReadLogFile(path, {});
      EXPECT_EQ(log.t, csv.t);
      EXPECT_EQ(log.mode, csv.mode);
      EXPECT_EQ(log.phi_l, csv.phi_l);
      EXPECT_EQ(log.F_s, csv.F_s);
      EXPECT_EQ(log.omega_l, csv.omega_l);
      EXPECT_TRUE(log.has_omega_l);
      EXPECT_FALSE(log.has_tau_h);
      EXPECT_FALSE(log.rows_are_lines);
      EXPECT_EQ(log.line, (std::vector<int>{1, 2, 3, 4}));
      // Detected by the header too, whatever the extension.
      fs::rename(path, Path("log.bin"));
      EXPECT_TRUE(IsMatFile(Path("log.bin"))) << version;
      EXPECT_EQ(ReadLogFile(Path("log.bin"), {}).t, csv.t);
    }
  }
  std::ofstream(Path("log.csv")) << kCsv;
  EXPECT_FALSE(IsMatFile(Path("log.csv")));
  EXPECT_TRUE(IsMatFile(Path("missing.MAT")));
}

TEST_F(MatFile, ColumnMapRenamesVariables) {
  std::vector<MatVarPtr> vars;
  vars.push_back(DoubleVar("time", 3, 1, {0, 1, 2}));
  vars.push_back(DoubleVar("mode", 3, 1, {1, 1, 1}));
  vars.push_back(DoubleVar("ankle_angle", 3, 1, {0.1, 0.2, 0.3}));
  vars.push_back(DoubleVar("F_s", 3, 1, {0, 0, 0}));
  ASSERT_TRUE(WriteMat(Path("log.mat"), MAT_FT_MAT5, vars));
  const id::LogColumnMap map = id::ParseLogColumnMap("t=time,phi_l=ankle_angle");
  EXPECT_EQ(ReadLogMat(Path("log.mat"), map).phi_l, (std::vector<double>{0.1, 0.2, 0.3}));
  test::ExpectInvalid([&] { ReadLogMat(Path("log.mat"), {}); },
                      "log.mat: missing required variable 't' (required: t, mode, phi_l, F_s)");
  test::ExpectInvalid([&] { ReadLogMat(Path("log.mat"), id::ParseLogColumnMap("t=time,phi_l=angle")); },
                      "log.mat: missing required variable 'angle' (phi_l)");
}

// Each refused variable, in place of phi_l, and the message it gets.
TEST_F(MatFile, RefusesEachMalformedVariableNamingIt) {
  std::size_t dims[2] = {4, 1};
  const auto with_phi = [&](MatVarPtr phi) {
    std::vector<MatVarPtr> vars;
    vars.push_back(DoubleVar("t", 4, 1, {0, 1, 2, 3}));
    vars.push_back(DoubleVar("mode", 4, 1, {1, 1, 1, 1}));
    vars.push_back(DoubleVar("F_s", 4, 1, {0, 0, 0, 0}));
    if (phi) vars.push_back(std::move(phi));
    return vars;
  };
  std::vector<std::pair<std::vector<MatVarPtr>, std::string>> cases;
  cases.emplace_back(with_phi(nullptr),
                     "log.mat: missing required variable 'phi_l' (required: t, mode, phi_l, F_s); the file holds t, mode, F_s");
  {
    const char* fields[] = {"x", nullptr};
    std::size_t one[2] = {1, 1};
    MatVarPtr s(Mat_VarCreateStruct2("phi_l", 2, one, fields));
    Mat_VarSetStructFieldByName(s.get(), "x", 0, DoubleVar("x", 1, 1, {1}).release());
    cases.emplace_back(with_phi(std::move(s)), "log.mat: variable 'phi_l': expected a real numeric vector, got a struct");
  }
  {
    MatVarPtr c(Mat_VarCreate("phi_l", MAT_C_CELL, MAT_T_CELL, 2, dims, nullptr, 0));
    for (int k = 0; k < 4; ++k) Mat_VarSetCell(c.get(), k, DoubleVar("", 1, 1, {0}).release());
    cases.emplace_back(with_phi(std::move(c)), "log.mat: variable 'phi_l': expected a real numeric vector, got a cell array");
  }
  cases.emplace_back(with_phi(NumericVar<std::uint8_t>("phi_l", MAT_C_CHAR, MAT_T_UINT8, 1, 4, {'a', 'b', 'c', 'd'})),
                     "log.mat: variable 'phi_l': expected a real numeric vector, got a char array");
  {
    std::vector<double> re = {0, 1, 2, 3}, im = {0, 0, 1, 0};
    mat_complex_split_t z = {re.data(), im.data()};
    cases.emplace_back(with_phi(MatVarPtr(Mat_VarCreate("phi_l", MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims, &z, MAT_F_COMPLEX))),
                       "log.mat: variable 'phi_l': expected a real numeric vector, got complex values");
  }
  {
    std::vector<mat_uint32_t> ir = {0}, jc = {0, 1};
    std::vector<double> data = {1.0};
    mat_sparse_t sp = {1, ir.data(), 1, jc.data(), 2, 1, data.data()};
    std::size_t d[2] = {4, 1};
    cases.emplace_back(with_phi(MatVarPtr(Mat_VarCreate("phi_l", MAT_C_SPARSE, MAT_T_DOUBLE, 2, d, &sp, 0))),
                       "log.mat: variable 'phi_l': expected a real numeric vector, got a sparse matrix");
  }
  cases.emplace_back(with_phi(DoubleVar("phi_l", 2, 2, {0, 0, 0, 0})),
                     "log.mat: variable 'phi_l': expected a row or column vector, got a 2x2 array");
  cases.emplace_back(with_phi(DoubleVar("phi_l", 0, 0, {})),
                     "log.mat: variable 'phi_l': empty (expected a vector with one value per sample)");
  cases.emplace_back(with_phi(DoubleVar("phi_l", 1, 3, {0, 0, 0})),
                     "log.mat: variable 'phi_l' has 3 elements, variable 't' has 4 (expected one value per sample in each)");
  cases.emplace_back(with_phi(DoubleVar("phi_l", 4, 1, {0, std::nan(""), 0, 0})),
                     "log.mat: variable 'phi_l', element 2: expected a finite number, got 'nan'");
  for (auto& [vars, expected] : cases) {
    const std::string path = Path("log.mat");
    ASSERT_TRUE(WriteMat(path, MAT_FT_MAT5, vars)) << expected;
    try {
      ReadLogMat(path, {});
      ADD_FAILURE() << "not refused: " << expected;
    } catch (const std::invalid_argument& e) {
      // The message names the file by its path: compare from the file name on.
      const std::string message = e.what();
      EXPECT_EQ(message.substr(message.find("log.mat")), expected);
    }
  }
}

TEST_F(MatFile, RefusesFilesThatAreNotMatFiles) {
  std::ofstream(Path("fake.mat")) << "t,mode,phi_l,F_s\n0,1,0,0\n";
  test::ExpectInvalid([&] { ReadLogFile(Path("fake.mat"), {}); },
                      "fake.mat: not a MAT file matio can read (expected MATLAB v5, v7 or v7.3)");
  test::ExpectInvalid([&] { ReadLogFile(Path("none.mat"), {}); }, "none.mat: cannot open log file");
  test::ExpectInvalid([&] { ReadLogFile(dir_.string(), {}); }, ": is a directory");
}

// matio is loaded at first use (matio_library.h): a library that is missing,
// or lacks a function mjls calls, is refused in one line naming it.
TEST(MatioLibrary, AMissingLibraryOrFunctionIsRefusedByName) {
  test::ExpectInvalid([] { LoadMatio("libmatio-mjls-missing.so.0"); },
                      "MAT files need libmatio-mjls-missing.so.0 (Debian: libmatio11, installed by scripts/setup.sh): ");
  test::ExpectInvalid([] { LoadMatio("libz.so.1"); }, "MAT files need libz.so.1, which lacks Mat_Open");
  EXPECT_NE(Matio().Open, nullptr);
}

TEST(MatlabName, FollowsMakeValidName) {
  EXPECT_EQ(MatlabName("J_h"), "J_h");
  EXPECT_EQ(MatlabName("case"), "xCase");  // a keyword
  EXPECT_EQ(MatlabName("1st"), "x1st");
  EXPECT_EQ(MatlabName("_a"), "x_a");
  EXPECT_EQ(MatlabName("a-b c"), "a_b_c");
  EXPECT_EQ(MatlabName(""), "x");
  EXPECT_EQ(MatlabName(std::string(70, 'a')).size(), 63u);
}

// Known answers for each rule of MatFileBytes, then the generic checker.
TEST_F(MatFile, ResultsBecomeMatlabVariablesByTheDocumentedRules) {
  const double inf = std::numeric_limits<double>::infinity();
  nlohmann::json j = {{"n", 2},
                      {"x", 0.1},
                      {"flag", true},
                      {"none", nullptr},
                      {"inf", inf},
                      {"text", "r \xCF\x83 \xE2\x89\xA4 1"},  // "r σ ≤ 1"
                      {"blank", ""},
                      {"v", {1, 2.5, nullptr}},
                      {"row", {{1, 2, 3}}},
                      {"m", {{1, 2}, {3, 4}, {5, 6}}},
                      {"bools", {true, false}},
                      {"empty", nlohmann::json::array()},
                      {"words", {"a", "bc"}},
                      {"modes", {{{"K", {{1, 2}}}, {"mode", 1}}, {{"K", {{3, 4}}}, {"mode", 2}}}},
                      {"mixed", {{{"a", 1}}, {{"b", 2}}}},
                      {"cube", {{{1, 2}, {3, 4}}, {{5, 6}, {7, 8}}}},
                      {"nested", {{"inner", {{"deep", "yes"}}}, {"case", 3}}},
                      {"1st", 1}};
  const std::string path = Path("out.mat");
  std::ofstream(path, std::ios::binary) << apps::MatFileBytes(j);
  test::MatFilePtr mat(Mat_Open(path.c_str(), MAT_ACC_RDONLY));
  ASSERT_TRUE(mat);
  EXPECT_EQ(Mat_GetVersion(mat.get()), MAT_FT_MAT5);
  const auto read = [&](const char* name) { return MatVarPtr(Mat_VarRead(mat.get(), name)); };
  const auto dims = [](const MatVarPtr& v) { return std::make_pair(v->dims[0], v->dims[1]); };
  using D = std::pair<std::size_t, std::size_t>;
  MatVarPtr v = read("m");
  ASSERT_TRUE(v);
  EXPECT_EQ(v->class_type, MAT_C_DOUBLE);
  EXPECT_EQ(dims(v), D(3, 2));
  const double* m = static_cast<const double*>(v->data);
  EXPECT_EQ(std::vector<double>(m, m + 6), (std::vector<double>{1, 3, 5, 2, 4, 6}));  // column-major
  EXPECT_EQ(dims(read("row")), D(1, 3));
  v = read("v");
  EXPECT_EQ(dims(v), D(3, 1));
  EXPECT_TRUE(std::isnan(static_cast<const double*>(v->data)[2]));
  EXPECT_TRUE(std::isinf(static_cast<const double*>(read("inf")->data)[0]));
  v = read("flag");
  EXPECT_TRUE(v->isLogical);
  EXPECT_EQ(dims(read("empty")), D(0, 0));
  v = read("text");
  ASSERT_EQ(v->class_type, MAT_C_CHAR);
  EXPECT_EQ(std::u16string(static_cast<const char16_t*>(v->data), v->dims[1]), u"r \u03C3 \u2264 1");
  EXPECT_EQ(dims(read("blank")), D(0, 0));
  EXPECT_EQ(read("words")->class_type, MAT_C_CELL);
  v = read("modes");
  ASSERT_EQ(v->class_type, MAT_C_STRUCT);
  EXPECT_EQ(dims(v), D(2, 1));
  const matvar_t* K2 = Mat_VarGetStructFieldByName(v.get(), "K", 1);
  ASSERT_NE(K2, nullptr);
  EXPECT_EQ(static_cast<const double*>(K2->data)[1], 4.0);
  EXPECT_EQ(read("mixed")->class_type, MAT_C_CELL);  // objects with different keys
  v = read("cube");
  ASSERT_EQ(v->class_type, MAT_C_CELL);  // a list of matrices: a cell of matrices
  EXPECT_EQ(dims(v), D(2, 1));
  const matvar_t* second = Mat_VarGetCell(v.get(), 1);
  ASSERT_NE(second, nullptr);
  EXPECT_EQ(D(second->dims[0], second->dims[1]), D(2, 2));
  v = read("nested");
  EXPECT_NE(Mat_VarGetStructFieldByName(v.get(), "xCase", 0), nullptr);
  EXPECT_TRUE(read("x1st"));
  EXPECT_TRUE(test::MatFileMatchesJson(path, j));
  // The checker does fail: a changed value, a missing key.
  j["m"][2][1] = 7;
  EXPECT_FALSE(test::MatFileMatchesJson(path, j));
  j.erase("m");
  EXPECT_FALSE(test::MatFileMatchesJson(path, j));
}

}  // namespace
}  // namespace mjls::io
