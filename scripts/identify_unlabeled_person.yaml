# A person (and robot) no test uses: the truth of scripts/identify_unlabeled_acceptance.sh
# and scripts/identify_bootstrap_coverage.py.
sample_time: 0.002
robot: {J_plat: 0.04, C_plat: 0.4, jacobian: 0.09}
human_modes:
  - {J_h: 0.05, C_h: 2.5, K_h: 120.0}
  - {J_h: 0.015, C_h: 0.6, K_h: 25.0}
transition: [[0.0, 1.0], [1.0, 0.0]]
