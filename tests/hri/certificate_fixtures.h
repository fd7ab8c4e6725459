#pragma once

// Shared by certificate_test.cc and certificate_honesty_test.cc: a person's distribution
// around the paper's humans and a region reaching into instability (K_v up to 90 with the
// paper's LQR design: about a third of the plants fail somewhere on it).

#include "mjls/hri/certificate.h"
#include "mjls/hri/human_distribution.h"
#include "robustness_fixtures.h"

namespace mjls::test {

inline hri::HumanDistribution PersonDistribution() {
  hri::HumanDistribution d;
  Eigen::Matrix3d S1, S2;
  S1 << 0.0025, 0.0, 0.0025, 0.0, 0.0225, 0.0, 0.0025, 0.0, 0.01;
  S2 << 0.01, 0.0, 0.0, 0.0, 0.0625, -0.015, 0.0, -0.015, 0.04;
  d.modes = {{PaperHumans()[0], S1}, {PaperHumans()[1], S2}};
  d.inflation = 1.5;
  d.session_relative_std = {0.02, 0.05, 0.05};
  return d;
}

inline hri::CertifyOptions RegionReachingInstability(int plants, std::uint64_t seed) {
  hri::CertifyOptions o;
  o.study.plants = plants;
  o.study.human_distribution = PersonDistribution();
  o.study.K_v_min = 0.0;
  o.study.K_v_max = 90.0;
  o.study.B_v_min = 0.0;
  o.study.B_v_max = 2.0;
  o.study.grid_K = 4;
  o.study.grid_B = 3;
  o.study.seed = seed;
  o.confidence = 0.99;
  return o;
}

}  // namespace mjls::test
