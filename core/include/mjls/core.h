#pragma once

// Umbrella header of mjls::core: generic discrete-time Markov jump linear
// systems, x_{k+1} = F_θ x_k + B_θ u_k (Eigen only).
//
// Conventions of every mjls::core function:
// - Sign: u = K_i x (K already holds the minus sign, as in the paper), so the
//   closed loop is A_i = F_i + B_i K_i.
// - Units: core is unit-free; gains, costs and radii are in the units of the
//   F, B, Q, R you pass. Time is the step index k (one sample).
// - Modes are 0-based in the API (i = 0..s−1) and 1-based in messages.
// - Errors: bad input (sizes, a non-stochastic P, Q not PSD, R not PD, NaN,
//   invalid options) throws std::invalid_argument naming the field and the
//   mode; numerical outcomes (not converged, diverged, ill-conditioned) are
//   reported in the result (termination, residual, message), never thrown.
// - Complexity: s modes, n states, m inputs; the mean-square operator has
//   s·n(n+1)/2 unknowns, so its eigen- and linear solves cost O(s³n⁶).
// - Options structs have IsValid(std::string* why): false, with the field and
//   what was expected in *why; functions taking them throw that message as
//   std::invalid_argument. Enums have ToString/FromString; FromString returns
//   false for an unknown name and leaves its output unchanged.
// - Thread safety: free functions and const members may be called
//   concurrently. The batched-verdict kernels behind hri's studies
//   (StabilityKernel, SpectralRadiusSolver) live in core/internal and are not installed.
#include "mjls/core/design.h"
#include "mjls/core/discretization.h"
#include "mjls/core/distribution.h"
#include "mjls/core/format.h"
#include "mjls/core/jump_linear_system.h"
#include "mjls/core/markov_chain.h"
#include "mjls/core/mode_detection.h"
#include "mjls/core/parallel_for.h"
#include "mjls/core/progress.h"
#include "mjls/core/resource_bounds.h"
#include "mjls/core/riccati.h"
#include "mjls/core/robust_regulator.h"
#include "mjls/core/second_moment.h"
#include "mjls/core/stability.h"
#include "mjls/core/statistics.h"
#include "mjls/core/types.h"
