#pragma once

// matio, the MAT-file library, loaded when a MAT file is first read or
// written (dlopen) rather than at every start of mjls. Through HDF5 (v7.3
// files), which Debian builds with libcurl, OpenSSL, Kerberos and LDAP, it
// brings 40 of the executable's 76 shared libraries and about half of its
// start-up time (README, "Start-up time"). matio's types and constants come
// from its header as before; its functions, and the one HDF5 function used,
// through this table.

#include <string>

#include <hdf5.h>
#include <matio.h>

namespace mjls::io {

struct MatioLibrary {
  decltype(&::Mat_Open) Open;
  decltype(&::Mat_CreateVer) CreateVer;
  decltype(&::Mat_Close) Close;
  decltype(&::Mat_GetDir) GetDir;
  decltype(&::Mat_LogInitFunc) LogInitFunc;
  decltype(&::Mat_VarCreate) VarCreate;
  decltype(&::Mat_VarCreateStruct2) VarCreateStruct2;
  decltype(&::Mat_VarFree) VarFree;
  decltype(&::Mat_VarRead) VarRead;
  decltype(&::Mat_VarSetCell) VarSetCell;
  decltype(&::Mat_VarSetStructFieldByName) VarSetStructFieldByName;
  decltype(&::Mat_VarWrite) VarWrite;
  decltype(&::H5Eset_auto2) H5Eset_auto2;
};

/// Loads the shared library `soname` and its functions; throws BadInput
/// ("MAT files need <soname> ...: <reason>") when it or a function is missing.
MatioLibrary LoadMatio(const std::string& soname);

/// The matio mjls was built against (its SONAME), loaded on the first call,
/// with matio's logger and HDF5's error printing silenced (mjls's messages
/// name the file and the variable): matio's errors and warnings are kept for
/// TakeMatioProblem instead. Throws as LoadMatio, on every call until it loads.
const MatioLibrary& Matio();

/// The first error or warning matio logged since the last call (e.g.
/// "InflateData: Read beyond EOF error: ..." for a cut compressed variable),
/// "" when none; clears it. matio returns such variables as if they were
/// whole, so a reader checks this after every read.
std::string TakeMatioProblem();

}  // namespace mjls::io
