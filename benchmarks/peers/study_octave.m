% Octave peer of `mjls analyze` (variable impedance, both criteria).
%
% Usage: octave --no-gui --norc -q study_octave.m SPEC.json [PLANTS [OUT.json [SEED]]]
%   SPEC.json  written by spec.py (scenario constants + mjls's own gains)
%   PLANTS     perturbed plants (0 or absent: the spec's)
%   OUT.json   write the result as JSON
%   SEED       Octave RNG seed (default: the spec's seed)
%
% The same study as hri::RunRobustnessStudy, computed independently:
%  1. perturbed human plants, eq. (23): per plant and mode J_h, C_h, K_h drawn
%     from N(nominal, (rel * nominal)^2), redrawn until J_h > 0, C_h >= 0,
%     K_h >= 0 (Octave's own RNG: fractions agree within sampling error only);
%  2. the SRPAR + human plant (eqs. 20-22), discretized here with a zero-order
%     hold (Octave's expm of the augmented matrix), augmented with the force
%     integrator;
%  3. the impedance closed loop (eqs. 16-18) on the K_v x B_v grid,
%     A_i = F_i + B_i K_i + c B_r [-B_v -K_v] (C2 + D2 K_i), all grid points
%     of a plant built at once (vectorized);
%  4. per-mode max_i r(A_i) <= 1 + tol (paper eq. 19) and mean-square
%     r(T) < 1 - tol, T the second-moment operator (T X)_j = sum_i p_ij A_i X_i A_i'
%     on symmetric matrices (s n(n+1)/2 = 20 unknowns), built vectorized per plant.
% Octave has no batched eig: the radii are one eig call per matrix.

1;  % a script file, not a function file

function v = grid_linspace(lo, hi, n)
  % as hri::Linspace: inclusive, exact end point, n = 1 gives lo
  if n == 1
    v = lo;
  else
    v = lo + (hi - lo) * (0:n-1) / (n - 1);
    v(end) = hi;
  end
end

function h = perturbed_humans(nominal, rel, plants)
  % eq. (23): plants x S x 3 array [J_h C_h K_h], truncated as mjls does
  S = rows(nominal);
  mu = reshape(nominal, [1 S 3]);
  sigma = abs(reshape(rel(:)', [1 1 3]) .* mu);
  h = mu + sigma .* randn(plants, S, 3);
  while true
    bad = false(size(h));
    bad(:, :, 1) = h(:, :, 1) <= 0;
    bad(:, :, 2:3) = h(:, :, 2:3) < 0;
    bad = bad & (repmat(sigma, plants, 1, 1) > 0);
    if !any(bad(:))
      break;
    end
    redraw = mu + sigma .* randn(plants, S, 3);
    h(bad) = redraw(bad);
  end
end

function [F, B] = discrete_plant(robot, J_h, C_h, K_h, Ts)
  % ZOH of x_a = [dF_s; F_s; phi_l] with input omega_m, then the integrator
  J_l = robot.J_plat + J_h;
  C_l = robot.C_plat + C_h;
  K_l = K_h;
  Ks = robot.K_s; J = robot.jacobian;
  M = robot.rho^2 * (robot.J_p + robot.N_p^2 * robot.J_m);
  Bm = robot.rho^2 * (robot.C_p + robot.N_p^2 * robot.C_m);
  rn = robot.rho * robot.N_p;
  Ac = [-C_l / J_l, -Ks / M - (K_l + Ks * J^2) / J_l, 0;
        1, 0, 0;
        -1 / (Ks * J), 0, 0];
  Bc = [Ks / rn * (C_l / J_l - Bm / M) + rn * Ks * robot.C_m / M; 0; 1 / (rn * J)];
  E = expm([Ac, Bc; zeros(1, 4)] * Ts);   % [e^{A Ts}, int e^{A t} dt B; 0 1]
  F = zeros(4);
  F(1:3, 1:3) = E(1:3, 1:3);
  F(4, 2) = -Ts;                          % C_a Ts, C_a = [0 -1 0]
  F(4, 4) = 1;
  B = [E(1:3, 4); 0];
end

function r = spectral_radius(M)
  if all(isfinite(M(:)))
    r = max(abs(eig(M)));
  else
    r = Inf;
  end
end

args = argv();
if numel(args) < 1
  error("usage: octave study_octave.m SPEC.json [PLANTS [OUT.json [SEED]]]");
end
spec = jsondecode(fileread(args{1}));
plants = spec.plants;
if numel(args) >= 2 && str2double(args{2}) > 0
  plants = round(str2double(args{2}));
end
out_json = "";
if numel(args) >= 3
  out_json = args{3};
end
seed = spec.seed;
if numel(args) >= 4
  seed = str2double(args{4});
end

Ts = spec.sample_time;
robot = spec.robot;
P = spec.transition;                 % jsondecode gives S x S
K = spec.gains;                      % S x 4
S = rows(K);
n = 4;
tol = spec.tolerance;
c = spec.reference_gain;
kv = grid_linspace(spec.K_v(1), spec.K_v(2), spec.grid(1));
bv = grid_linspace(spec.B_v(1), spec.B_v(2), spec.grid(2));
[BVg, KVg] = meshgrid(bv, kv);       % KVg(iK, iB)
% mjls orders points iK * nB + iB: B_v fastest
KV = reshape(KVg.', 1, []);
BV = reshape(BVg.', 1, []);
G = numel(KV);

% Symmetric basis: rows (r, c), r <= c, and columns (a, b), a <= b, in the
% same order; Y(k, l) = A(r,a) A(c,b) + [a < b] A(r,b) A(c,a).
[cc, rr] = meshgrid(1:n, 1:n);
keep = rr <= cc;
% column-major triu order, the same set as numpy's row-major triu: sort as (r, c)
pairs = sortrows([rr(keep), cc(keep)]);
r_i = pairs(:, 1); c_i = pairs(:, 2);
d = numel(r_i);
[L, Kk] = meshgrid(1:d, 1:d);        % Kk row index k, L column index l, column-major over (k, l)
Rk = r_i(Kk(:)); Ck = c_i(Kk(:)); Al = r_i(L(:)); Bl = c_i(L(:));
i1 = Rk + n * (Al - 1); i2 = Ck + n * (Bl - 1);
i3 = Rk + n * (Bl - 1); i4 = Ck + n * (Al - 1);
off = double(Al != Bl);

C2 = [-1 / (robot.K_s * robot.jacobian), 0, 0, 0; 0, 0, 1, 0];
D2 = [1 / (robot.rho * robot.N_p * robot.jacobian); 0];
Br = [0; 0; 0; Ts];
Gw = zeros(n, n, S); Gp = zeros(n, n, S);
for i = 1:S
  Z = C2 + D2 * K(i, :);             % rows omega_l, phi_l
  Gw(:, :, i) = c * Br * Z(1, :);
  Gp(:, :, i) = c * Br * Z(2, :);
end

tic;
randn("state", seed);
humans = perturbed_humans(spec.human_modes, spec.relative_std, plants);
pm = zeros(plants, G);
ms = zeros(plants, G);
A = zeros(n, n, G, S);
T = zeros(S * d, S * d, G);
for p = 1:plants
  for i = 1:S
    [F, B] = discrete_plant(robot, humans(p, i, 1), humans(p, i, 2), humans(p, i, 3), Ts);
    A1 = F + B * K(i, :);
    % all grid points at once: A(:, :, g, i) = A1 - B_v(g) Gw - K_v(g) Gp
    A(:, :, :, i) = A1 - reshape(BV, 1, 1, G) .* Gw(:, :, i) - reshape(KV, 1, 1, G) .* Gp(:, :, i);
  end
  Af = reshape(A, n * n, G, S);
  Y = reshape(Af(i1, :, :) .* Af(i2, :, :) + off .* (Af(i3, :, :) .* Af(i4, :, :)), d, d, G, S);
  for i = 1:S
    for j = 1:S
      T((j-1)*d+1:j*d, (i-1)*d+1:i*d, :) = P(i, j) * Y(:, :, :, i);
    end
  end
  for g = 1:G
    w = 0;
    for i = 1:S
      w = max(w, spectral_radius(A(:, :, g, i)));
    end
    pm(p, g) = w;
    ms(p, g) = spectral_radius(T(:, :, g));
  end
end
seconds = toc;

stable_pm = pm <= 1 + tol;
stable_ms = ms < 1 - tol;
tests = plants * G;
res = struct();
res.implementation = "octave";
res.plants = plants;
res.grid = spec.grid(:)';
res.tests = tests;
res.seconds = seconds;
res.tests_per_second = tests / seconds;
res.per_mode_stable_fraction = mean(stable_pm(:));
res.mss_stable_fraction = mean(stable_ms(:));
% Var over plants of each plant's stable fraction over the grid (run.sh's rule)
res.per_mode_per_plant_variance = var(mean(stable_pm, 2));
res.mss_per_plant_variance = var(mean(stable_ms, 2));
res.per_mode_only = sum(stable_pm(:) & !stable_ms(:));
res.mss_only = sum(stable_ms(:) & !stable_pm(:));
res.worst_per_mode_radius = max(pm(:));
res.worst_mss_radius = max(ms(:));
res.grid_worst_per_mode_radius = max(pm, [], 1);
res.grid_worst_mss_radius = max(ms, [], 1);
res.octave = version();
res.blas = version("-blas");
res.lapack = version("-lapack");

printf("octave %s: %d plants x %d grid points = %d tests (%.3f s, %.0f tests/s)\n", ...
       version(), plants, G, tests, seconds, tests / seconds);
printf("  stable (per-mode, max r(A_i) <= 1 + %g): %.4f %%, worst radius %.10g\n", ...
       tol, 100 * res.per_mode_stable_fraction, res.worst_per_mode_radius);
printf("  stable (mean-square, r(T) < 1 - %g): %.4f %%, worst radius %.10g\n", ...
       tol, 100 * res.mss_stable_fraction, res.worst_mss_radius);
printf("  per-mode stable but not MSS: %d tests; MSS but not per-mode stable: %d tests\n", ...
       res.per_mode_only, res.mss_only);
if !isempty(out_json)
  fid = fopen(out_json, "w");
  fputs(fid, jsonencode(res));
  fputs(fid, "\n");
  fclose(fid);
end
