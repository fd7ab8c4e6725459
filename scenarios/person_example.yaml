# An example person for `mjls certify` (docs/certify.md): scenarios/srpar_paper.yaml
# (robot, chain, weights: see that file for where each value comes from) with
# robustness.relative_std replaced by a person's plant distribution
# (robustness.human_distribution) and the impedance region to certify.
# The distribution's numbers are ILLUSTRATIVE, not identified from a person.
# SI units throughout.

sample_time: 0.002            # T_s = 2 ms, paper Section 5.2

# The SRPAR robot (ball-screw linear SEA driving a 4-link ankle platform).
# The paper takes these from Jutinico et al. 2017, Table I, which is NOT
# available here. The values below are OUR ESTIMATES for a ball-screw linear
# SEA of this size, not the paper's numbers (`mjls calibrate` fits them to
# Table 3: scenarios/srpar_calibrated.yaml).
robot:
  K_s: 2.0e5                  # spring stiffness [N/m]; estimate: linear SEA die springs, 1e4..1e6 N/m
  jacobian: 0.1               # J, lever arm of the 4-link mechanism [m] (tau = J F); estimate: ~10 cm at the ankle
  J_plat: 0.05                # platform inertia about the ankle axis [kg m^2]; estimate: foot plate + links
  C_plat: 0.5                 # platform viscous damping [N m s/rad]; estimate
  J_m: 1.8e-5                 # motor rotor inertia [kg m^2]; estimate: 150-200 W brushless DC motor datasheet range
  C_m: 1.0e-5                 # motor viscous damping [N m s/rad]; estimate: datasheet-order friction
  J_p: 1.0e-6                 # ball-screw + pulley inertia [kg m^2]; estimate: 12 mm screw, 0.2 m long
  C_p: 0.0                    # ball-screw damping [N m s/rad]; estimate: neglected
  N_p: 1.0                    # pulley ratio motor -> screw [-]; estimate: 1:1 belt
  rho: 1256.6                 # rotational-to-linear factor of the screw [rad/m]; = 2 pi / lead, lead 5 mm (estimate)

human_modes:                  # paper Table 1 (based on Lee et al. 2016)
  - {J_h: 0.08, C_h: 5.0, K_h: 200.0}   # theta = 1, active
  - {J_h: 0.02, C_h: 0.5, K_h: 20.0}    # theta = 2, passive

transition: [[0.6, 0.4], [0.4, 0.6]]    # paper Table 2

lqr:                          # paper Table 2
  Q_diag: [1.0, 250.0, 1.0, 10.0e6]
  R: 0.5
  terminal: 1.0e10            # P_i(N) = 1e10 I_4
  horizon: 2500               # N backward steps (not in the paper; finite horizon; the phi_l gain depends on N)

rr:                           # RR-DMJLS (Cerri & Terra); paper Table 4 is NOT available
  mu: 1.0e12                  # penalty; our choice: smallest decade where RR without uncertainty matches LQR-DMJLS
                              # to 0.1 % (P ~ 1e10 needs mu >> 1e10); see `mjls calibrate --no-fit --mu-sweep`
  alpha: 0.5                  # lambda = (1 + alpha) ||mu H^T H||; our choice
  uncertainty: derived        # `derived`: bound covering the eq. (23) plants (DeriveSrparUncertainty, ours,
                              # not the paper's); or a list of per-mode {H, E_F, E_B} matrices

impedance:                    # eqs. (1), (15)-(18)
  K_v: 50.0                   # [N m/rad], the interaction test of Section 6.1
  B_v: 1.0                    # [N m s/rad], Section 6.1
  epsilon: 0.03               # Section 6
  reference: force            # force: F_d = tau_d / J (physically consistent); torque: tau_d used as F_d (eq. 15 literally)

robustness:                   # Section 6, eq. (23)
  plants_per_mode: 1000       # paper: one thousand perturbed plants per mode
  # One person's plant distribution (docs/certify.md): per mode, in mode order,
  # log(J_h, C_h, K_h) ~ N(log mean, inflation^2 * log_covariance + diag(log(1 + session_relative_std^2))).
  # ILLUSTRATIVE numbers, not identified from anyone: log standard deviations 0.05-0.25 with
  # correlations 0.5 (J_h, K_h; mode 1) and -0.3 (C_h, K_h; mode 2). It replaces relative_std.
  human_distribution:
    - mean: {J_h: 0.08, C_h: 5.0, K_h: 200.0}
      log_covariance: [[0.0025, 0.0, 0.0025], [0.0, 0.0225, 0.0], [0.0025, 0.0, 0.01]]
    - mean: {J_h: 0.02, C_h: 0.5, K_h: 20.0}
      log_covariance: [[0.01, 0.0, 0.0], [0.0, 0.0625, -0.015], [0.0, -0.015, 0.04]]
  inflation: 1.5                                   # kappa: multiplies the fit's covariance by kappa^2
  session_relative_std: {J_h: 0.02, C_h: 0.05, K_h: 0.05}   # day-to-day spread, added in log space
  K_v: [0.0, 80.0]            # the impedance region to certify (mjls certify): K_v x B_v
  B_v: [0.0, 2.0]
  grid: [9, 3]                # inclusive linspace points (nK, nB)
  seed: 20240601              # our choice; each plant draws from PlantStream(seed, index)
  tolerance: 1.0e-9           # verdict tolerance: per-mode radius <= 1 + tol, MSS radius < 1 - tol

simulation:                   # Section 6.1 interaction test; the paper does not give these, all our choices
  controller: rr              # Section 6.1 uses RR-DMJLS
  K_v: 50.0                   # Section 6.1
  B_v: 1.0                    # Section 6.1
  duration: 10.0              # [s]
  seed: 7                     # mode sequence draws
  initial_mode: 1             # 1-based; start active
  mean_dwell: 1.0             # [s] per mode: the run draws its modes from the chain per step with this mean dwell and
                              # the jumps of `transition` (core::PerStepChain; the 2 ms chain itself switches every
                              # few ms, unreadable in Fig. 5). Omit it to run on `transition` per step as it is
  reference: {amplitude: 0.2, frequency: 0.5}      # phi_d = A sin(2 pi f t) [rad, Hz], omega_d = dphi_d/dt
  human_torque: {amplitude: [2.0, 0.0], frequency: 0.3}  # tau_h = a_theta sin(2 pi f t) [N m]: active user pushes, passive foot is carried
  phi_m_feedback: true        # feed the phi_m disturbance of eq. (20) back through phi_m = rho N_p (J phi_l + F_s/K_s)
