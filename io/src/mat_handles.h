#pragma once

// Owning handles for matio's file and variable pointers (io/src/mat_file.cc and
// the MAT tests), freed through the loaded matio (matio_library.h). Kept out of
// mat_file.h so that its users need no matio header.

#include <memory>

#include <matio.h>

#include "matio_library.h"

namespace mjls::io {

struct MatCloser {
  void operator()(mat_t* mat) const { Matio().Close(mat); }
};
struct VarFreer {
  void operator()(matvar_t* var) const { Matio().VarFree(var); }
};
using MatPtr = std::unique_ptr<mat_t, MatCloser>;
using VarPtr = std::unique_ptr<matvar_t, VarFreer>;

}  // namespace mjls::io
