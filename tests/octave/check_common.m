% check_common.m -- what check_plant.m and check_response.m share: the control
% package loaded, the failure count, and the helpers that print "ok - ..." or
% "FAIL - ..." for each assertion (the caller exits with the count).
1; % a script, not a function file
pkg load control
fails = 0;
function s = ifelse_str(c, a, b)
  if c
    s = a;
  else
    s = b;
  end
end
function e = rel_diff(a, b)
  e = max(abs(a(:) - b(:))) / max(max(abs(b(:))), realmin);
end
function r = report(ok, what, value)
  if ok
    printf("ok - %s (%.3g)\n", what, value);
  else
    printf("FAIL - %s (%.3g)\n", what, value);
  end
  r = !ok;
end
