# An ALTERNATIVE to the default scenarios/srpar_paper.yaml: identical except the
# robot constants and the horizon, which `mjls calibrate` fitted so that
# LQR-DMJLS comes closest to the published Table 3 gains. Run it with
#   mjls reproduce --scenario scenarios/srpar_calibrated.yaml
# Paper: "Complementary Stability of Markovian Systems: Series Elastic Actuators
# and Human-Robot Interaction" (seed/), Sections 5-6; equations in DESIGN.md.
# SI units throughout. Every value says where it comes from.

sample_time: 0.002            # T_s = 2 ms, paper Section 5.2

# The SRPAR robot (ball-screw linear SEA driving a 4-link ankle platform).
# The paper takes these from Jutinico et al. 2017, Table I, which is NOT
# available here. The values below are NOT the paper's and NOT Jutinico et
# al.'s: they were FITTED by `mjls calibrate --fit-horizon --multistarts 8`
# (Ceres, log-parameters, bounds start/100..start*100) so that LQR-DMJLS
# reproduces the published Table 3 gains, starting from plausible values for a
# ball-screw linear SEA of this size (K_s 2e5, jacobian 0.1, J_plat 0.05,
# C_plat 0.5, J_m 1.8e-5, C_p 1e-4, rho 1256.6). The fit does NOT reach the
# published rounding (4 of 8 gains within it, worst K2 off by 9 %; README),
# and jacobian sits on its lower bound: the model cannot reproduce Table 3 with
# physically plausible numbers. C_m, J_p and N_p do not enter the gains
# independently (C_m cancels; J_p, J_m only via M_meq; N_p with rho) and were
# kept at their starting values.
robot:
  K_s: 19194.167              # spring stiffness [N/m]; fitted (start 2e5)
  jacobian: 0.001             # J, lever arm of the 4-link mechanism [m] (tau = J F); fitted, AT ITS LOWER BOUND (start 0.1)
  J_plat: 0.052773125         # platform inertia about the ankle axis [kg m^2]; fitted (start 0.05)
  C_plat: 10.468654           # platform viscous damping [N m s/rad]; fitted (start 0.5)
  J_m: 1.1627957e-4           # motor rotor inertia [kg m^2]; fitted (start 1.8e-5; the gains see only M_meq)
  C_m: 1.0e-5                 # motor viscous damping [N m s/rad]; estimate, kept fixed: not identifiable (cancels from B_a)
  J_p: 1.0e-6                 # ball-screw + pulley inertia [kg m^2]; estimate (12 mm screw, 0.2 m long), kept fixed (only M_meq counts)
  C_p: 0.0090795538           # ball-screw damping [N m s/rad]; fitted (start 1e-4)
  N_p: 1.0                    # pulley ratio motor -> screw [-]; estimate (1:1 belt), kept fixed (enters with rho)
  rho: 115.72735              # rotational-to-linear factor of the screw [rad/m] (= 2 pi / lead); fitted (start 1256.6, lead 5 mm)

human_modes:                  # paper Table 1 (based on Lee et al. 2016)
  - {J_h: 0.08, C_h: 5.0, K_h: 200.0}   # theta = 1, active
  - {J_h: 0.02, C_h: 0.5, K_h: 20.0}    # theta = 2, passive

transition: [[0.6, 0.4], [0.4, 0.6]]    # paper Table 2

lqr:                          # paper Table 2
  Q_diag: [1.0, 250.0, 1.0, 10.0e6]
  R: 0.5
  terminal: 1.0e10            # P_i(N) = 1e10 I_4
  horizon: 1012               # N backward steps (not in the paper); fitted by `mjls calibrate --fit-horizon` (the phi_l gain K3 ~ 1/N)

rr:                           # RR-DMJLS (Cerri & Terra); paper Table 4 is NOT available
  mu: 1.0e12                  # penalty; our choice: smallest decade where RR without uncertainty matches LQR-DMJLS to 0.1 %
                              # (P ~ 1e10 needs mu >> 1e10); with the derived uncertainty every mu >= 1e6 gives the
                              # E_F + E_B K = 0 limit (K_int = 0), see README `mjls calibrate --mu-sweep`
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
  relative_std: {J_h: 0.08, C_h: 0.2, K_h: 0.2}   # eq. (23)
  K_v: [0.0, 100.0]           # variable-impedance range, Section 6
  B_v: [0.0, 20.0]            # Section 6
  grid: [11, 11]              # inclusive linspace points (nK, nB); not in the paper, our choice (steps 10 and 2)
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
