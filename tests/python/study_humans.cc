// study_humans SCENARIO PLANTS: the perturbed humans (eq. 23) that
// hri::StudyScenario draws for the scenario's robustness study of PLANTS plants,
// as JSON {"seed": S, "humans": [[[J_h, C_h, K_h] per mode] per plant]} with 17
// significant digits (exact doubles). A test tool of test_numpy_peer.py: the
// NumPy peer studies the very plants mjls studied, so it can compare every
// test's radius instead of fractions of independent draws.

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "mjls/hri/study.h"
#include "mjls/io/scenario_file.h"

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: study_humans SCENARIO PLANTS\n");
    return 2;
  }
  try {
    const mjls::hri::Scenario sc = mjls::io::LoadScenario(argv[1]);
    mjls::hri::ScenarioStudyOptions options;
    options.plants = std::stoi(argv[2]);
    options.grid = std::array<int, 2>{1, 1};
    options.fractions_only = true;
    const mjls::hri::ScenarioStudy study = mjls::hri::StudyScenario(sc, options);
    const auto& humans = study.result.humans;
    const std::size_t s = static_cast<std::size_t>(sc.num_modes());
    std::printf("{\"seed\": %llu, \"humans\": [", static_cast<unsigned long long>(study.seed));
    for (std::size_t k = 0; k < humans.size(); ++k) {
      const bool first_mode = k % s == 0, last_mode = k % s == s - 1;
      std::printf("%s%s[%.17g, %.17g, %.17g]%s", first_mode && k > 0 ? ", " : "", first_mode ? "[" : ", ",
                  humans[k].J_h, humans[k].C_h, humans[k].K_h, last_mode ? "]" : "");
    }
    std::printf("]}\n");
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "study_humans: %s\n", e.what());
    return 1;
  }
}
