% check_plant.m -- Octave's control package, a client no one here wrote, reads
% the plant flexmodal statespace exported (issue 14) and checks it against
% what flexmodal says in the JSON written beside the .mat:
%   pole(ss(A,B,C,D))   = +-i 2 pi f of every mode (zeta = 0), to 1e-9 relative;
%   dcgain              = the full model's static gain (JSON static_gain.full), to
%                         1e-9 relative to the largest gain (a free hub: the
%                         elastic part, the rigid block's two states left out);
%   the .mat's A, B, C, D equal the JSON's to 1e-15 relative (the same doubles:
%   flexmodal prints round-trip digits, Octave 7's jsondecode reads them to an
%   ulp or two).
%   the same poles against `flexmodal modal`'s frequencies for the deck (its
%   JSON, fe_hz), to 1e-9 relative.
%   where closed{f} is not empty: dcgain against that closed form, to 1e-10.
% Expects in the workspace: files, a cell array of {plant json, mat, modal json}
% rows, and closed, a cell array of one (possibly empty) gain vector per row.
1; % a script, not a function file
source([fileparts(mfilename("fullpath")) "/check_common.m"]); % pkg, fails, report
for f = 1:rows(files)
  j = jsondecode(fileread(files{f, 1}));
  x = load(files{f, 2});
  name = files{f, 2};
  sys = ss(x.A, x.B, x.C, x.D);
  hz = [j.modes.hz](:);
  w = sort([2 * pi * hz; 2 * pi * hz]);
  p = pole(sys);
  got = sort(abs(imag(p)));
  rel = abs(got - w) ./ max(w, 1);
  rel(w > 0) = abs(got(w > 0) ./ w(w > 0) - 1);
  fails += report(max(rel) < 1e-9, sprintf("%s: poles against the JSON's frequencies", name), max(rel));
  mj = jsondecode(fileread(files{f, 3}));
  mhz = [mj.modes.fe_hz](:);
  mw = sort([2 * pi * mhz(1:numel(hz)); 2 * pi * mhz(1:numel(hz))]);
  rel = abs(got - mw) ./ max(mw, 1);
  rel(mw > 0) = abs(got(mw > 0) ./ mw(mw > 0) - 1);
  fails += report(max(rel) < 1e-9, sprintf("%s: poles against modal's frequencies", name), max(rel));
  fails += report(max(abs(real(p))) < 1e-9 * max(w), sprintf("%s: zeta = 0, Re(pole) = 0", name), max(abs(real(p))));
  e = max([rel_diff(x.A, j.A), rel_diff(x.B, j.B), rel_diff(x.C, j.C), rel_diff(x.D, j.D)]);
  fails += report(e < 1e-15 && isequal(size(x.C), size(j.C)), ...
                  sprintf("%s: the .mat's A, B, C, D are the JSON's", name), e);
  nr = sum([j.modes.rigid]);
  keep = 2 * nr + 1:rows(x.A);
  g = dcgain(ss(x.A(keep, keep), x.B(keep), x.C(:, keep), x.D));
  full = j.static_gain.full(:);
  err = max(abs(g - full)) / max(abs(full));
  fails += report(err < 1e-9, sprintf("%s: dcgain against flexmodal's full-model static gain%s", ...
                                       name, ifelse_str(nr, " (elastic)", "")), err);
  if exist("closed", "var") && !isempty(closed{f})
    e = max(abs(g(:) - closed{f}(:)) ./ abs(closed{f}(:)));
    fails += report(e < 1e-10, sprintf("%s: dcgain against the closed form", name), e);
  end
  printf("%s: dcgain", name); printf(" %.12g", g); printf("\n");
end
exit(fails > 0);
