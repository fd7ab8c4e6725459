#include "mjls/core/distribution.h"

namespace mjls::core {

Block BlockOf(int count, int parts, int k) {
  auto begin_of = [count, parts](int j) {
    return static_cast<int>(static_cast<long long>(count) * j / parts);
  };
  return {begin_of(k), begin_of(k + 1)};
}

}  // namespace mjls::core
