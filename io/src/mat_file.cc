#include "mjls/io/mat_file.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <memory>
#include <sstream>
#include <string>
#include <unistd.h>
#include <vector>

#include <matio.h>
#include <zlib.h>

#include "mjls/io/yaml_fields.h"
#include "mat_handles.h"
#include "mat_variables.h"
#include "matio_library.h"

namespace mjls::io {
namespace {

namespace id = mjls::identification;

// ---------------------------------------------------------------- reading logs

// What a variable is, for "expected a real numeric vector, got <this>".
std::string Describe(const MatVariable& var) {
  switch (var.class_type) {
    case MAT_C_CELL: return "a cell array";
    case MAT_C_STRUCT: return "a struct";
    case MAT_C_OBJECT: return "an object";
    case MAT_C_CHAR: return "a char array";
    case MAT_C_SPARSE: return "a sparse matrix";
    case MAT_C_FUNCTION: return "a function handle";
    case MAT_C_OPAQUE: return "an opaque object (a string, table or class instance)";
    default: break;
  }
  std::string size;
  for (std::size_t d = 0; d < var.dims.size(); ++d) size += (d ? "x" : "") + std::to_string(var.dims[d]);
  if (var.is_complex) return "complex values";
  return "a " + size + " array";
}

template <typename T>
void AppendAs(const std::string& data, std::vector<double>* out) {
  for (std::size_t at = 0; at + sizeof(T) <= data.size(); at += sizeof(T)) {
    T x;
    std::memcpy(&x, data.data() + at, sizeof x);
    out->push_back(static_cast<double>(x));
  }
}

std::vector<double> ToDoubles(const MatVariable& var) {
  std::vector<double> out;
  out.reserve(var.data.size() / std::max<std::uint64_t>(1, MatElementBytes(var.class_type)));
  switch (var.class_type) {
    case MAT_C_DOUBLE: AppendAs<double>(var.data, &out); break;
    case MAT_C_SINGLE: AppendAs<float>(var.data, &out); break;
    case MAT_C_INT8: AppendAs<std::int8_t>(var.data, &out); break;
    case MAT_C_UINT8: AppendAs<std::uint8_t>(var.data, &out); break;
    case MAT_C_INT16: AppendAs<std::int16_t>(var.data, &out); break;
    case MAT_C_UINT16: AppendAs<std::uint16_t>(var.data, &out); break;
    case MAT_C_INT32: AppendAs<std::int32_t>(var.data, &out); break;
    case MAT_C_UINT32: AppendAs<std::uint32_t>(var.data, &out); break;
    case MAT_C_INT64: AppendAs<std::int64_t>(var.data, &out); break;
    case MAT_C_UINT64: AppendAs<std::uint64_t>(var.data, &out); break;
    default: break;
  }
  return out;
}

// One log variable as doubles; the checks that make it a real numeric vector.
// matio hands back a variable whose compressed data ended early as if it were
// whole (it only logs a warning): what it logged makes the read fail.
std::vector<double> ReadVariable(MatVariableReader* reader, std::size_t index, const std::string& where) {
  const MatVariable var = reader->Read(index, kMaxDataFileBytes, where);
  if (!var.problem.empty()) throw BadInput(where + ": cannot be read, the file is damaged (" + var.problem + ")");
  if (!var.found) throw BadInput(where + ": cannot be read (a damaged file, or a class matio does not read)");
  if (MatElementBytes(var.class_type) == 0 || var.is_complex)
    throw BadInput(where + ": expected a real numeric vector, got " + Describe(var));
  std::uint64_t n = 1, longest = 0;
  bool overflow = false;
  for (const std::uint64_t d : var.dims) {
    overflow = overflow || (d != 0 && n > std::numeric_limits<std::uint64_t>::max() / d);
    n *= d, longest = std::max(longest, d);
  }
  if (n == 0 && !overflow) throw BadInput(where + ": empty (expected a vector with one value per sample)");
  if (n != longest || overflow) throw BadInput(where + ": expected a row or column vector, got " + Describe(var));
  if (!var.has_data) throw BadInput(where + ": cannot be read (no data)");
  return ToDoubles(var);
}

// The bytes a compressed (miCOMPRESSED) variable inflates to, or false when it
// does not inflate to the end of its zlib stream with a valid Adler-32
// checksum. matio stops inflating once it has the bytes it expects, so flipped
// bytes can pass it unseen.
bool InflateWhole(const char* data, std::size_t size, std::string* inflated) {
  z_stream z{};
  if (inflateInit(&z) != Z_OK) return false;
  z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(data));
  z.avail_in = static_cast<uInt>(size);
  unsigned char out[1 << 15];
  int status = Z_OK;
  while (status == Z_OK) {
    z.next_out = out;
    z.avail_out = sizeof out;
    status = inflate(&z, Z_NO_FLUSH);
    inflated->append(reinterpret_cast<const char*>(out), sizeof out - z.avail_out);
  }
  inflateEnd(&z);
  return status == Z_STREAM_END;
}

// A v5 file's bytes with the file's byte order.
struct V5Bytes {
  const std::string& bytes;
  bool swap;
  std::uint32_t Word(std::size_t at) const {
    std::uint32_t v = 0;
    for (int k = 0; k < 4; ++k)
      v |= static_cast<std::uint32_t>(static_cast<unsigned char>(bytes[at + (swap ? 3 - k : k)])) << (8 * k);
    return v;
  }
};

// Bytes per element of a v5 data type (miINT8 .. miUINT64), 0 for others.
std::uint64_t V5TypeSize(std::uint32_t type) {
  switch (type) {
    case 1: case 2: return 1;            // miINT8, miUINT8
    case 3: case 4: return 2;            // miINT16, miUINT16
    case 5: case 6: case 7: return 4;    // miINT32, miUINT32, miSINGLE
    case 9: case 12: case 13: return 8;  // miDOUBLE, miINT64, miUINT64
    default: return 0;
  }
}

// Why the data elements in [at, end) of a variable (miMATRIX) are damaged, ""
// when they are not: each element must end inside the variable (matio
// allocates what a tag claims: a 687-byte file whose data claimed 3.4 GB took
// 29 s and 1.9 GB before being refused), and a numeric array's real and
// imaginary parts must hold exactly the elements its dimensions say. Cells and
// structs hold variables of their own, checked to `depth` levels.
std::string MatrixDamage(const V5Bytes& b, std::size_t at, std::size_t end, int depth) {
  if (depth > 16) return "nested deeper than 16 levels";
  int index = 0;
  std::uint32_t array_class = 0;
  std::uint64_t count = 0;  // elements by the dimensions
  for (; at + 8 <= end; ++index) {
    const std::uint32_t tag = b.Word(at);
    const bool small = (tag >> 16) != 0;  // small data element: the data is in the tag
    const std::uint32_t type = small ? tag & 0xFFFF : tag;
    const std::uint64_t length = small ? tag >> 16 : b.Word(at + 4);
    const std::uint64_t data = small ? at + 4 : at + 8;
    if ((small && length > 4) || data + length > end)
      return "an element claims " + std::to_string(length) + " bytes, its variable holds " +
             std::to_string(end - data);
    const bool in_variable = depth > 0;  // depth 0: the elements a compressed variable inflates to
    if (in_variable && index == 0 && length >= 4) array_class = b.Word(data) & 0xFF;  // array flags
    if (in_variable && index == 1 && type == 5) {                                     // dimensions (miINT32)
      count = 1;
      for (std::uint64_t k = 0; k + 4 <= length; k += 4)
        count = std::min<std::uint64_t>(count * b.Word(data + k), std::uint64_t{1} << 62);
    }
    const bool numeric = in_variable && array_class >= 6 && array_class <= 15;  // mxDOUBLE_CLASS .. mxUINT64_CLASS
    if (numeric && index >= 3 && V5TypeSize(type) != 0 && count * V5TypeSize(type) != length)
      return "its dimensions give " + std::to_string(count) + " elements, its data holds " +
             std::to_string(length / V5TypeSize(type));
    if (type == 14 && !small) {  // a variable inside a cell or struct
      const std::string inner = MatrixDamage(b, data, data + length, depth + 1);
      if (!inner.empty()) return inner;
    }
    at = small ? at + 8 : static_cast<std::size_t>((data + length + 7) / 8 * 8);
  }
  return "";
}

// Why a MATLAB v5/v7 file is damaged ("" when it is not, or for a v7.3 (HDF5)
// file, whose library checks its own sizes): each top-level element's tag gives
// its length, and the last one of a cut file ends past the end (matio reads a
// cut uncompressed variable without a word); a compressed variable must
// inflate whole with a valid checksum; inside each variable, MatrixDamage.
std::string V5Damage(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  // A v5 file by what matio reads (the byte-order mark "IM" or "MI"; version 0x0200 is v7.3, HDF5),
  // not by its descriptive text, which matio ignores.
  if (bytes.size() < 128) return "";
  const std::string mark = bytes.substr(126, 2), version = bytes.substr(124, 2);
  if ((mark != "IM" && mark != "MI") || version == std::string("\0\2", 2) || version == std::string("\2\0", 2))
    return "";
  const V5Bytes file{bytes, bytes[126] == 'M' && bytes[127] == 'I'};  // swapped: the other endianness
  std::size_t at = 128;
  for (int element = 1; at + 8 <= bytes.size(); ++element) {
    const std::uint32_t type = file.Word(at);
    if ((type >> 16) != 0) {  // small data element: the data is in the tag
      at += 8;
      continue;
    }
    const std::uint64_t end = at + 8 + static_cast<std::uint64_t>(file.Word(at + 4));
    if (end > bytes.size())
      return "cut short: its variable " + std::to_string(element) + " needs " + std::to_string(end) +
             " bytes, the file has " + std::to_string(bytes.size()) + " (an interrupted copy or download?)";
    std::string inner;
    if (type == 15) {
      std::string inflated;
      if (!InflateWhole(bytes.data() + at + 8, file.Word(at + 4), &inflated))
        return "damaged: its compressed variable " + std::to_string(element) +
               " does not inflate whole or fails its checksum";
      inner = MatrixDamage(V5Bytes{inflated, file.swap}, 0, inflated.size(), 0);
    } else if (type == 14) {
      inner = MatrixDamage(file, at + 8, static_cast<std::size_t>(end), 1);
    }
    if (!inner.empty()) return "damaged: in its variable " + std::to_string(element) + ", " + inner;
    at = static_cast<std::size_t>(type == 15 ? end : (end + 7) / 8 * 8);  // miCOMPRESSED is not padded
  }
  return at < bytes.size() ? "cut short: " + std::to_string(bytes.size() - at) + " bytes after the last variable "
                                 "are less than a variable's tag"
                           : "";
}

// ------------------------------------------------------------- writing results

std::u16string Utf16(const std::string& s) {
  std::u16string out;
  for (std::size_t i = 0; i < s.size();) {
    const unsigned char c = s[i];
    const int extra = c < 0x80 ? 0 : (c >> 5) == 6 ? 1 : (c >> 4) == 14 ? 2 : (c >> 3) == 30 ? 3 : -1;
    char32_t cp = extra == 0 ? c : extra == 1 ? c & 0x1F : extra == 2 ? c & 0x0F : c & 0x07;
    bool ok = extra >= 0 && i + extra < s.size();
    for (int k = 1; ok && k <= extra; ++k) {
      const unsigned char cc = s[i + k];
      ok = (cc >> 6) == 2;
      cp = (cp << 6) | (cc & 0x3F);
    }
    if (!ok) cp = 0xFFFD, i += 1;  // not UTF-8: the replacement character
    else i += extra + 1;
    if (cp >= 0x10000) {
      cp -= 0x10000;
      out.push_back(static_cast<char16_t>(0xD800 + (cp >> 10)));
      out.push_back(static_cast<char16_t>(0xDC00 + (cp & 0x3FF)));
    } else {
      out.push_back(static_cast<char16_t>(cp));
    }
  }
  return out;
}

VarPtr Doubles(const std::string& name, std::size_t rows, std::size_t cols, std::vector<double> data) {
  std::size_t dims[2] = {rows, cols};
  return VarPtr(Matio().VarCreate(name.c_str(), MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims, data.data(), 0));
}

double NumberOf(const nlohmann::json& j) {
  return j.is_null() ? std::numeric_limits<double>::quiet_NaN() : j.get<double>();
}

VarPtr ToMatVar(const std::string& name, const nlohmann::json& j);

// The keys of `object` as distinct valid field names.
std::vector<std::string> FieldNames(const nlohmann::json& object) {
  std::vector<std::string> names;
  for (const auto& item : object.items()) {
    std::string name = MatlabName(item.key());
    for (int k = 1; std::find(names.begin(), names.end(), name) != names.end(); ++k)
      name = MatlabName(item.key()).substr(0, 60) + "_" + std::to_string(k);
    names.push_back(name);
  }
  return names;
}

// N×1 struct array of `objects`, all with the keys of objects[0].
VarPtr StructArray(const std::string& name, const std::vector<const nlohmann::json*>& objects) {
  const std::vector<std::string> fields = FieldNames(*objects[0]);
  std::vector<const char*> field_ptrs;
  for (const auto& f : fields) field_ptrs.push_back(f.c_str());
  field_ptrs.push_back(nullptr);
  const std::size_t dims[2] = {objects.size(), 1};
  VarPtr var(Matio().VarCreateStruct2(name.c_str(), 2, dims, field_ptrs.data()));
  for (std::size_t i = 0; i < objects.size(); ++i) {
    std::size_t f = 0;
    for (const auto& item : objects[i]->items()) {
      Matio().VarSetStructFieldByName(var.get(), fields[f].c_str(), i, ToMatVar(fields[f], item.value()).release());
      ++f;
    }
  }
  return var;
}

bool IsNumberOrNull(const nlohmann::json& j) { return j.is_number() || j.is_null(); }

VarPtr ArrayVar(const std::string& name, const nlohmann::json& a) {
  const std::size_t n = a.size();
  if (n == 0) return Doubles(name, 0, 0, {});
  const auto all = [&](auto pred) { return std::all_of(a.begin(), a.end(), pred); };
  if (all(IsNumberOrNull)) {
    std::vector<double> data;
    for (const auto& x : a) data.push_back(NumberOf(x));
    return Doubles(name, n, 1, data);
  }
  if (all([](const nlohmann::json& x) { return x.is_boolean(); })) {
    std::vector<std::uint8_t> data;
    for (const auto& x : a) data.push_back(x.get<bool>() ? 1 : 0);
    std::size_t dims[2] = {n, 1};
    return VarPtr(Matio().VarCreate(name.c_str(), MAT_C_UINT8, MAT_T_UINT8, 2, dims, data.data(), MAT_F_LOGICAL));
  }
  const std::size_t cols = a[0].is_array() ? a[0].size() : 0;
  if (cols > 0 && all([&](const nlohmann::json& row) {
        return row.is_array() && row.size() == cols && std::all_of(row.begin(), row.end(), IsNumberOrNull);
      })) {
    std::vector<double> data(n * cols);
    for (std::size_t r = 0; r < n; ++r)
      for (std::size_t c = 0; c < cols; ++c) data[r + c * n] = NumberOf(a[r][c]);  // column-major
    return Doubles(name, n, cols, data);
  }
  const auto keys = [](const nlohmann::json& o) {
    std::vector<std::string> k;
    for (const auto& item : o.items()) k.push_back(item.key());
    return k;
  };
  if (a[0].is_object() &&
      all([&](const nlohmann::json& x) { return x.is_object() && keys(x) == keys(a[0]); })) {
    std::vector<const nlohmann::json*> objects;
    for (const auto& x : a) objects.push_back(&x);
    return StructArray(name, objects);
  }
  std::size_t dims[2] = {n, 1};
  VarPtr cell(Matio().VarCreate(name.c_str(), MAT_C_CELL, MAT_T_CELL, 2, dims, nullptr, 0));
  for (std::size_t i = 0; i < n; ++i) Matio().VarSetCell(cell.get(), static_cast<int>(i), ToMatVar("", a[i]).release());
  return cell;
}

VarPtr ToMatVar(const std::string& name, const nlohmann::json& j) {
  if (j.is_object()) return StructArray(name, {&j});
  if (j.is_array()) return ArrayVar(name, j);
  if (j.is_boolean()) {
    std::uint8_t value = j.get<bool>() ? 1 : 0;
    std::size_t dims[2] = {1, 1};
    return VarPtr(Matio().VarCreate(name.c_str(), MAT_C_UINT8, MAT_T_UINT8, 2, dims, &value, MAT_F_LOGICAL));
  }
  if (j.is_string()) {
    std::u16string text = Utf16(j.get<std::string>());
    std::size_t dims[2] = {text.empty() ? 0u : 1u, text.size()};
    return VarPtr(Matio().VarCreate(name.c_str(), MAT_C_CHAR, MAT_T_UINT16, 2, dims, text.data(), 0));
  }
  return Doubles(name, 1, 1, {NumberOf(j)});
}

}  // namespace

bool IsMatFile(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  if (ext == ".mat") return true;
  std::ifstream in(path, std::ios::binary);
  char header[19] = {};
  in.read(header, sizeof header);
  const std::string start(header, static_cast<std::size_t>(in.gcount()));
  return start == "MATLAB 5.0 MAT-file" || start == "MATLAB 7.3 MAT-file";
}

id::ExperimentLog ReadLogMat(const std::string& path, const id::LogColumnMap& map, bool mode_required) {
  (void)CheckInputFileSize(path, kMaxDataFileBytes, "MAT log");
  if (!std::ifstream(path, std::ios::binary)) throw BadInput(path + ": cannot open log file");
  MatVariableReader reader(path);  // matio runs in a child process (mat_variables.h)
  if (!reader.Opened()) throw BadInput(path + ": not a MAT file matio can read (expected MATLAB v5, v7 or v7.3)");
  if (const std::string damage = V5Damage(path); !damage.empty()) throw BadInput(path + ": " + damage);
  const std::vector<std::string> dir = reader.Directory();
  std::vector<std::string> names;
  std::vector<std::size_t> dir_index;  // of each name
  for (std::size_t i = 0; i < dir.size(); ++i)
    if (!dir[i].empty()) names.push_back(dir[i]), dir_index.push_back(i);
  std::vector<int> index;
  try {
    index = id::FindLogColumns(names, map, path, "variable", mode_required);
  } catch (const std::invalid_argument& e) {
    std::string found;
    for (std::size_t i = 0; i < names.size() && i < 12; ++i) found += (i ? ", " : "") + names[i];
    if (names.size() > 12) found += ", ...";
    throw BadInput(std::string(e.what()) + (names.empty() ? "; the file holds no variable matio can read"
                                                           : "; the file holds " + found));
  }

  id::RawLog raw;
  raw.source = path;
  raw.rows_are_lines = false;
  int first = -1;  // the first variable read, whose length the others must have
  for (int c = 0; c < id::kNumLogColumns; ++c) {
    if (index[c] < 0) continue;
    raw.name[c] = names[index[c]];
    const std::string where = path + ": variable " + id::LogColumnLabel(raw, c);
    raw.value[c] = ReadVariable(&reader, dir_index[index[c]], where);
    if (first < 0) first = c;
    if (raw.value[c].size() != raw.value[first].size())
      throw BadInput(where + " has " + std::to_string(raw.value[c].size()) + " elements, variable " +
                     id::LogColumnLabel(raw, first) + " has " + std::to_string(raw.value[first].size()) +
                     " (expected one value per sample in each)");
  }
  reader.Finish();
  for (std::size_t k = 1; k <= raw.value[first].size(); ++k) raw.row.push_back(static_cast<int>(k));
  return id::ValidateLog(raw);
}

id::ExperimentLog ReadLogFile(const std::string& path, const id::LogColumnMap& map, bool mode_required) {
  if (IsMatFile(path)) return ReadLogMat(path, map, mode_required);
  std::error_code ec;
  // A binary file (/dev/zero, an image) is refused on its first block, not read up to the 1 GiB bound.
  if (CheckInputFileSize(path, kMaxDataFileBytes, "log file") || !std::filesystem::exists(path, ec)) {
    if (std::filesystem::exists(path, ec)) RefuseBinaryFile(path, "CSV log");
    return id::ReadLogCsv(path, map, mode_required);  // its messages for a missing file
  }
  std::istringstream in(ReadInputFile(path, kMaxDataFileBytes, "log file", /*text_only=*/true));  // a device, a pipe
  return id::ParseLogCsv(in, path, map, mode_required);
}

std::string MatlabName(const std::string& key) {
  static const char* const kKeywords[] = {"break",  "case",   "catch",    "classdef",   "continue", "else",
                                          "elseif", "end",    "for",      "function",   "global",   "if",
                                          "otherwise", "parfor", "persistent", "return", "spmd",     "switch",
                                          "try",    "while"};
  if (std::find(std::begin(kKeywords), std::end(kKeywords), key) != std::end(kKeywords))
    return "x" + std::string(1, static_cast<char>(std::toupper(key[0]))) + key.substr(1);
  std::string name;
  for (const unsigned char c : key) name += std::isalnum(c) || c == '_' ? static_cast<char>(c) : '_';
  if (name.empty() || !std::isalpha(static_cast<unsigned char>(name[0]))) name = "x" + name;
  return name.substr(0, 63);
}

void WriteMatFile(const nlohmann::json& result, const std::string& path) {
  MatPtr mat(Matio().CreateVer(path.c_str(), "MATLAB 5.0 MAT-file, written by mjls", MAT_FT_MAT5));
  if (!mat) throw BadInput("cannot write the MAT file " + path);
  const std::vector<std::string> names = FieldNames(result);
  std::size_t i = 0;
  for (const auto& item : result.items()) {
    VarPtr var = ToMatVar(names[i++], item.value());
    if (!var || Matio().VarWrite(mat.get(), var.get(), MAT_COMPRESSION_ZLIB) != 0)
      throw BadInput("cannot write variable '" + item.key() + "' to the MAT file " + path);
  }
  if (Matio().Close(mat.release()) != 0) throw BadInput("cannot write the MAT file " + path);
}

}  // namespace mjls::io
