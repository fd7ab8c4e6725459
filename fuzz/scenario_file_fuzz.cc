// libFuzzer: any bytes as a scenario file are read by the rules of `mjls
// reproduce|analyze|tune` (LoadYamlText's caps, RefuseProblemFile, then
// ParseScenario, which validates) and of `mjls identify` (ParseRobot); each
// either succeeds or throws std::invalid_argument (BadInput), nothing else. A
// scenario that parses survives EmitScenario → ParseScenario → EmitScenario
// unchanged (the file `--scenario-out` writes reads back as the same scenario).

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include "mjls/io/scenario_file.h"
#include "mjls/io/yaml_fields.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  YAML::Node root;
  try {
    root = mjls::io::LoadYamlText(std::string(reinterpret_cast<const char*>(data), size), "fuzz.yaml");
  } catch (const std::invalid_argument&) {
    return 0;
  }
  try {
    if (root.IsMap() && root["robot"]) (void)mjls::io::ParseRobot(root["robot"]);
  } catch (const std::invalid_argument&) {
  }
  std::string emitted;
  try {
    mjls::io::RefuseProblemFile(root);
    emitted = mjls::io::EmitScenario(mjls::io::ParseScenario(root));
  } catch (const std::invalid_argument&) {
    return 0;
  }
  // A parsed scenario must read back: any exception here is a finding.
  const std::string again = mjls::io::EmitScenario(
      mjls::io::ParseScenario(mjls::io::LoadYamlText(emitted, "emitted.yaml")));
  if (again != emitted) std::abort();  // the written scenario does not read back as itself
  return 0;
}
