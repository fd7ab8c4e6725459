// libFuzzer: any bytes as a design problem file are parsed by the rules of
// `mjls design` (LoadYamlText's caps, then io::ParseDesignProblem) and either give
// a problem or std::invalid_argument (BadInput); nothing else.

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "mjls/io/problem_file.h"
#include "mjls/io/yaml_fields.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const YAML::Node root =
        mjls::io::LoadYamlText(std::string(reinterpret_cast<const char*>(data), size), "fuzz.yaml");
    (void)mjls::io::ParseDesignProblem(root);
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
