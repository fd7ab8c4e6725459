// libFuzzer: any bytes as a gains file (`mjls stability --gains`, `analyze
// --gains`) are parsed by LoadYamlText's caps and ParseGains, for the sizes of
// the SRPAR model (2 modes, 1 input, 4 states) and of a 3-mode, 2-input,
// 3-state system, with and without a declared sign; the result is gains of
// those sizes or std::invalid_argument (BadInput), nothing else.

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include "mjls/io/gains_file.h"
#include "mjls/io/yaml_fields.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using mjls::io::GainConvention;
  try {
    const YAML::Node root =
        mjls::io::LoadYamlText(std::string(reinterpret_cast<const char*>(data), size), "fuzz.yaml");
    struct Shape {
      int modes, inputs, states;
    };
    for (const Shape s : {Shape{2, 1, 4}, Shape{3, 2, 3}}) {
      for (const GainConvention c : {GainConvention::kUnspecified, GainConvention::kNegated}) {
        try {
          const auto K = mjls::io::ParseGains(root, "fuzz.yaml", s.modes, s.inputs, s.states, c);
          if (static_cast<int>(K.size()) != s.modes) std::abort();
          for (const auto& k : K)
            if (k.rows() != s.inputs || k.cols() != s.states || !k.allFinite()) std::abort();
        } catch (const std::invalid_argument&) {
        }
      }
    }
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
