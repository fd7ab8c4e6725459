#include "matio_library.h"

#include <dlfcn.h>

#include <mutex>
#include <string>

#include "mjls/io/yaml_fields.h"

#ifndef MJLS_MATIO_SONAME
#error "MJLS_MATIO_SONAME (the SONAME of the matio library, e.g. libmatio.so.11) is set by apps/CMakeLists.txt"
#endif

namespace mjls::io {

namespace {

template <typename F>
void Resolve(void* handle, const std::string& soname, const char* name, F* f) {
  *f = reinterpret_cast<F>(dlsym(handle, name));  // dlsym searches the library and its dependencies
  if (*f == nullptr) throw BadInput("MAT files need " + soname + ", which lacks " + name + " (a different matio?)");
}

}  // namespace

MatioLibrary LoadMatio(const std::string& soname) {
  // Never unloaded: matio keeps state, and the handles it returned may outlive any scope here.
  void* handle = dlopen(soname.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (handle == nullptr) {
    const char* why = dlerror();
    throw BadInput("MAT files need " + soname + " (Debian: libmatio11, installed by scripts/setup.sh): " +
                   (why != nullptr ? why : "not found"));
  }
  MatioLibrary m;
  Resolve(handle, soname, "Mat_Open", &m.Open);
  Resolve(handle, soname, "Mat_CreateVer", &m.CreateVer);
  Resolve(handle, soname, "Mat_Close", &m.Close);
  Resolve(handle, soname, "Mat_GetDir", &m.GetDir);
  Resolve(handle, soname, "Mat_LogInitFunc", &m.LogInitFunc);
  Resolve(handle, soname, "Mat_VarCreate", &m.VarCreate);
  Resolve(handle, soname, "Mat_VarCreateStruct2", &m.VarCreateStruct2);
  Resolve(handle, soname, "Mat_VarFree", &m.VarFree);
  Resolve(handle, soname, "Mat_VarRead", &m.VarRead);
  Resolve(handle, soname, "Mat_VarSetCell", &m.VarSetCell);
  Resolve(handle, soname, "Mat_VarSetStructFieldByName", &m.VarSetStructFieldByName);
  Resolve(handle, soname, "Mat_VarWrite", &m.VarWrite);
  Resolve(handle, soname, "H5Eset_auto2", &m.H5Eset_auto2);
  return m;
}

namespace {

std::mutex& ProblemMutex() {
  static std::mutex mutex;
  return mutex;
}

std::string& Problem() {
  static std::string problem;
  return problem;
}

}  // namespace

std::string TakeMatioProblem() {
  const std::lock_guard<std::mutex> lock(ProblemMutex());
  std::string out;
  out.swap(Problem());
  return out;
}

const MatioLibrary& Matio() {
  // A failed load throws out of the initializer, so the next call tries again.
  static const MatioLibrary library = [] {
    MatioLibrary m = LoadMatio(MJLS_MATIO_SONAME);
    m.LogInitFunc("mjls", [](int level, char* message) {
      if (level > (MATIO_LOG_LEVEL_WARNING) || message == nullptr) return;  // messages and debug output
      const std::lock_guard<std::mutex> lock(ProblemMutex());
      if (Problem().empty()) Problem() = message;
    });
    m.H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    return m;
  }();
  return library;
}

}  // namespace mjls::io
