% check_response.m -- Octave's control package, a client no one here wrote,
% simulates the plant flexmodal statespace exported (issue 14) and checks it
% against flexmodal's own response and simulate:
%   bode: freqresp(ss(A,B,C,D), 2 pi f) at every frequency of `flexmodal
%         response --format json` against its reduced_mag and
%         reduced_phase_deg (the same plant: the same deck, --modes, zeta 0),
%         as complex numbers |G_octave - G_flexmodal| / |G_flexmodal| < 1e-9
%         (magnitude and phase both: a phase error dphi alone gives dphi rad);
%         the magnitude in dB to 1e-7 dB and the phase to 1e-7 deg are the
%         same statement, printed for the reader.
%   zero: zero(ss(A,B,C,D)) against the JSON's reduced_zeros, each within
%         1e-8 relative (measured 1e-10), and no Octave zero below twice
%         their largest that flexmodal does not list.
%   lsim: the motion-driven plant (hub_acceleration -> tip_deflection) under
%         the hub acceleration of a quintic move, lsim with first-order hold
%         on a grid of dt, against the w_tip column of `flexmodal simulate
%         --out` of the same move (full FE, tension-free link, the same dt),
%         max |y_octave - w_tip| / max |w_tip| < lsim_tol (set by the caller,
%         with its reasoning: the move is small enough that simulate's
%         geometric nonlinearity is below it).
% Expects in the workspace:
%   bode_files: rows {response json, plant .mat}
%   lsim_files: rows {plant .mat, simulate history .csv, angle deg, duration s,
%               start s[, the history at half the step]}: with the sixth,
%               simulate's O(dt^2) error is extrapolated away (Richardson) and
%               the order checked (error ratio 4 +- 0.2)
%   lsim_tol:   the tolerance of the lsim comparison (relative to max |w_tip|)
1; % a script, not a function file
source([fileparts(mfilename("fullpath")) "/check_common.m"]); % pkg, fails, report
for f = 1:rows(bode_files)
  j = jsondecode(fileread(bode_files{f, 1}));
  x = load(bode_files{f, 2});
  name = bode_files{f, 1};
  sys = ss(x.A, x.B, x.C, x.D);
  hz = [j.points.hz](:);
  mag = [j.points.reduced_mag](:);
  ph = [j.points.reduced_phase_deg](:);
  g = squeeze(freqresp(sys, 2 * pi * hz))(:);
  mine = mag .* exp(1i * ph * pi / 180);
  e = max(abs(g - mine) ./ abs(mine));
  fails += report(e < 1e-9, sprintf("%s: Octave's freqresp against response's reduced |G| and phase at %d points, 1e-9", ...
                                    name, numel(hz)), e);
  edb = max(abs(20 * log10(abs(g)) - 20 * log10(mag)));
  dph = angle(g ./ mine) * 180 / pi;
  printf("   %s: max |dB difference| %.3g dB, max |phase difference| %.3g deg\n", name, edb, max(abs(dph)));
  [bm, bp] = bode(sys, 2 * pi * hz);
  bm = bm(:);
  fails += report(max(abs(bm ./ mag - 1)) < 1e-9, sprintf("%s: bode's magnitude, 1e-9", name), ...
                  max(abs(bm ./ mag - 1)));
  % zero: Octave's transmission zeros of the same plant against response's
  % reduced_zeros (flexmodal's dggev of the Rosenbrock pencil, Im >= 0 listed):
  % each of flexmodal's has an Octave zero within 1e-8 of its modulus, and
  % each finite Octave zero with Im >= 0 up to twice the largest of them is
  % one of flexmodal's (no zero missed or invented)
  zo = zero(sys);
  zo = zo(isfinite(zo));
  zo = zo(imag(zo) >= -1e-9 * abs(zo));
  zf = zeros(0, 1);
  if isstruct(j.reduced_zeros)
    zf = [j.reduced_zeros.re](:) + 1i * [j.reduced_zeros.im](:);
  end
  ez = 0;
  for q = zf.'
    ez = max(ez, min([abs(zo - q); Inf]) / abs(q));
  end
  zmax = max([abs(zf); 0]);
  zin = zo(abs(zo) <= 2 * zmax);
  eo = 0;
  for q = zin.'
    eo = max(eo, min([abs(zf - q); Inf]) / abs(q));
  end
  fails += report(!isempty(zf) && ez < 1e-8 && eo < 1e-8, ...
                  sprintf("%s: Octave's zero against response's %d reduced zeros, 1e-8 (both ways; Octave's own: %d below 2 |z|max)", ...
                          name, numel(zf), numel(zin)), max(ez, eo));
end
for f = 1:rows(lsim_files)
  x = load(lsim_files{f, 1});
  h = dlmread(lsim_files{f, 2}, ",", 2, 0); % two header lines: units, names
  name = lsim_files{f, 2};
  A = lsim_files{f, 3} * pi / 180;
  T = lsim_files{f, 4};
  t0 = lsim_files{f, 5};
  t = h(:, 1);
  % theta = A (10 s^3 - 15 s^4 + 6 s^5), s = (t - t0)/T on the move, held after
  s = min(max((t - t0) / T, 0), 1);
  acc = A / T ^ 2 * (60 * s - 180 * s .^ 2 + 120 * s .^ 3);
  acc(t < t0 | t > t0 + T) = 0;
  sys = ss(x.A, x.B, x.C, x.D);
  y = lsim(sys, acc, t, zeros(rows(x.A), 1)); % control 3.4: first-order hold for a continuous plant
  w = h(:, 4);
  e = max(abs(y(:) - w)) / max(abs(w));
  if columns(lsim_files) >= 6 && !isempty(lsim_files{f, 6})
    % a second history at half the step: simulate's error is O(dt^2)
    % (average acceleration), so (4 w(dt/2) - w(dt)) / 3 at the common times
    % removes it; the ratio of the two errors (4 for that order) is printed
    h2 = dlmread(lsim_files{f, 6}, ",", 2, 0);
    t2 = h2(:, 1);
    s2 = min(max((t2 - t0) / T, 0), 1);
    acc2 = A / T ^ 2 * (60 * s2 - 180 * s2 .^ 2 + 120 * s2 .^ 3);
    acc2(t2 < t0 | t2 > t0 + T) = 0;
    y2 = lsim(sys, acc2, t2, zeros(rows(x.A), 1));
    w2 = h2(1:2:end, 4);
    e2 = max(abs(y2(1:2:end)(:) - w2)) / max(abs(w));
    wr = (4 * w2 - w) / 3;
    er = max(abs(y2(1:2:end)(:) - wr)) / max(abs(w));
    printf("   %s: error %.3g at dt, %.3g at dt/2 (ratio %.2f); extrapolated %.3g\n", name, e, e2, ...
           e / e2, er);
    fails += report(abs(e / e2 - 4) < 0.2, sprintf("%s: simulate converges to lsim at order 2 in dt", ...
                                                   name), e / e2);
    e = er;
  end
  fails += report(e < lsim_tol, sprintf("%s: Octave's lsim against simulate's w_tip over %d steps, %.0e", ...
                                        name, numel(t), lsim_tol), e);
  printf("   %s: max |w_tip| %.6g m, max |lsim - simulate| %.3g m\n", name, max(abs(w)), max(abs(y(:) - w)));
end
exit(fails > 0);
