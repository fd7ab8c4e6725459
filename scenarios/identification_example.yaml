# A minimal scenario for `mjls identify` and `mjls simulate --log` (tests and
# examples). `identify` needs only the robot section; `simulate` also needs
# human_modes and transition.
# The robot values equal those of srpar_paper.yaml, which are ESTIMATES (the
# paper's source, Jutinico et al. 2017 Table I, is not available here), not
# measured constants of a real platform.
sample_time: 0.002            # [s], 500 Hz logging
robot:
  J_plat: 0.05                # platform inertia about the ankle axis [kg m^2] (estimate)
  C_plat: 0.5                 # platform viscous damping [N m s/rad] (estimate)
  jacobian: 0.1               # tau = jacobian * F_s [m] (estimate)
human_modes:                  # paper Table 1
  - {J_h: 0.08, C_h: 5.0, K_h: 200.0}   # theta = 1, active
  - {J_h: 0.02, C_h: 0.5, K_h: 20.0}    # theta = 2, passive
transition: [[0.999, 0.001], [0.001, 0.999]]   # per 2 ms step (as everywhere): mean dwell 2 s per mode
