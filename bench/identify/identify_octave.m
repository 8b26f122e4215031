## Octave peer for bench/identify (MATLAB-like): the fit of identify_scipy.py with octave-optim's
## lsqnonlin (Levenberg-Marquardt, forward-difference Jacobian) around Octave's ode45
## (Dormand-Prince 5(4)), the same model (eqs 5-7, eq 12, contact events), input treatment
## (Whittaker-Henderson smoothing of v, 4th differences, half-power point at 10 x 60 Hz, then a
## natural cubic spline), residuals (sigma i1 0.05 A, z 1 mm), theta = log p, bounds p0/100 ...
## 100 p0, start = Table 1, RelTol 1e-6 and the absolute tolerances identify_scipy.py derives
## (rtol x each state's peak at the start, maglev's rule), passed in by run.sh.
## Stopping: TolFun 1e-6 (lsqnonlin: the fractional improvement of the cost; maglev's
## function_tolerance); FinDiffRelStep 1e-3 (as the SciPy peer's diff_step; lsqnonlin's default
## sqrt(eps) is far below the integrator's noise at RelTol 1e-6).
## Events: ode45 checks them at the output points (the trace's 5 kHz rows) and places them by
## linear interpolation; each is refined by fzero on the end state of a fresh ode45 run from the
## last row before it (as bench/simulate/simulate_octave.m).
##
## usage: octave --no-gui -q identify_octave.m TRACE_120 TRACE_170 ATOL MAGLEV_THETA MAX_ITER
##   ATOL: 4 comma-separated absolute tolerances; MAGLEV_THETA: maglev's 8 fitted values
##   (comma-separated, order R1,l1,R2,beta,alpha1,alpha2,beta1,beta2); MAX_ITER: lsqnonlin's
##   iteration limit (0: no fit, only the timed residual evaluations).
## prints "octave_<key> <value>" lines: the time of one residual evaluation at the start and
## its cost, the cost of maglev's optimum under this model, and the fit's time, iterations,
## residual evaluations and cost.
1;
warning ("off", "integrate_adaptive:unexpected_termination");  # stops at the events are intended
warning ("off", "Octave:shadowed-function");  # optim's dependency statistics shadows var()
pkg load optim

function tr = read_trace (path)
  fid = fopen (path);
  if (fid < 0) fprintf (stderr, "identify_octave: cannot open %s\n", path); exit (2); endif
  skip = 0;
  while (ischar (line = fgetl (fid)) && line(1) == "#") skip += 1; endwhile
  fclose (fid);
  names = strsplit (line, ",");
  d = dlmread (path, ",", skip + 1, 0, "emptyvalue", NaN);
  col = @(name) d(:, find (strcmp (names, name)));
  tr.t = col ("t");
  v = col ("v");  ok = ! isnan (v);
  tv = tr.t(ok);  v = v(ok);
  rate = (numel (tv) - 1) / (tv(end) - tv(1));
  lam = 1 / (2 * sin (pi * 600 / rate))^8;  # half-power point at 10 x 60 Hz
  n = numel (v);
  D = diff (speye (n), 4);
  s = (speye (n) + lam * (D' * D)) \ v;  # Whittaker-Henderson, 4th differences
  tr.knots = tv;  tr.coefs = natural_spline (tv, s);
  for c = {"i1", "z"}
    y = col (c{1});
    tr.rows.(c{1}) = find (! isnan (y));
    tr.data.(c{1}) = y(tr.rows.(c{1}));
  endfor
endfunction

function C = natural_spline (x, y)  # coefficients [h^3 h^2 h 1] per piece, s'' = 0 at both ends
  n = numel (x);  h = diff (x);  dy = diff (y) ./ h;
  A = spdiags ([[h; 0], 2 * ([0; h] + [h; 0]), [0; h]], -1:1, n, n);  # h_{i-1}, 2 (h_{i-1} + h_i), h_i
  A(1, :) = 0;  A(1, 1) = 1;  A(n, :) = 0;  A(n, n) = 1;
  r = [0; 6 * diff(dy); 0];
  m = A \ r;  # second derivatives at the knots
  C = [(m(2:end) - m(1:end-1)) ./ (6 * h), m(1:end-1) / 2, ...
       dy - h .* (2 * m(1:end-1) + m(2:end)) / 6, y(1:end-1)];
endfunction

function dx = rhs (t, x, p, tr, flying)  # eqs 5-7 with eq 12; at rest z and dz/dt stay 0
  k = min (max (lookup (tr.knots, t), 1), rows (tr.coefs));
  h = t - tr.knots(k);  c = tr.coefs(k, :);
  v = ((c(1) * h + c(2)) * h + c(3)) * h + c(4);
  e1 = p.alpha1 * exp (-p.beta1 * x(3));  e2 = p.alpha2 * exp (-p.beta2 * x(3));
  M = e1 + e2;  dM = -p.beta1 * e1 - p.beta2 * e2;
  vz = flying * x(4);
  u1 = v - p.R1 * x(1) - dM * vz * x(2);
  u2 = -p.R2 * x(2) - dM * vz * x(1);
  det = p.l1 * p.l2 - M * M;
  if (flying)
    dx = [(p.l2 * u1 - M * u2) / det; (p.l1 * u2 - M * u1) / det; x(4);
          (x(1) * x(2) * dM - p.beta * x(4)) / p.m - p.g];
  else
    dx = [(p.l2 * u1 - M * u2) / det; (p.l1 * u2 - M * u1) / det; 0; 0];
  endif
endfunction

function g = contact (x, p, flying)  # lift-off: m g - i1 i2 M'(z); landing: z
  if (flying)
    g = x(3);
  else
    g = p.m * p.g + x(1) * x(2) * (p.beta1 * p.alpha1 * exp (-p.beta1 * x(3))
                                   + p.beta2 * p.alpha2 * exp (-p.beta2 * x(3)));
  endif
endfunction

function [value, terminal, direction] = event (t, x, p, flying)
  value = contact (x, p, flying);  terminal = 1;  direction = -1;
endfunction

function [te, xe] = refine_event (f, t0, x0, t_est, p, flying, opts, t_end)
  g = @(tau) contact (ode45 (f, [t0 tau], x0, opts).y(:, end), p, flying);
  g0 = contact (x0, p, flying);
  t1 = t_est;
  while (sign (g (t1)) == sign (g0) && t1 < t_end)
    t1 = min (t1 + (t_est - t0), t_end);
  endwhile
  te = fzero (g, [t0 + (t_est - t0) * 1e-3, t1], optimset ("TolX", 1e-14));
  xe = ode45 (f, [t0 te], x0, opts).y(:, end);
endfunction

function X = simulate (p, tr, atol)  # states at every row of the trace, from rest at t(1)
  base = odeset ("RelTol", 1e-6, "AbsTol", atol);
  n = numel (tr.t);  X = zeros (n, 4);
  t = tr.t(1);  x = zeros (4, 1);  flying = false;  done = 1;
  while (done < n)
    f = @(tt, xx) rhs (tt, xx, p, tr, flying);
    opts = odeset (base, "Events", @(tt, xx) event (tt, xx, p, flying));
    tspan = [t; tr.t(done + 1:end)];
    [tt, xx] = ode45 (f, tspan, x, opts);
    if (tt(end) >= tspan(end))  # no event
      X(done + 1:n, :) = xx(2:end, :);
      break;
    endif
    before = find (tt < tt(end), 1, "last");  # the last row is ode45's linear event estimate
    X(done + 1:done + before - 1, :) = xx(2:before, :);
    done += before - 1;
    [t, x] = refine_event (f, tt(before), xx(before, :).', tt(end), p, flying, base, tspan(end));
    if (flying)  # inelastic landing; lifts again at once if the force exceeds m g
      x(3) = 0;  x(4) = 0;
      flying = contact (x, p, false) < 0;
    else
      x(4) = 0;  flying = true;
    endif
  endwhile
endfunction

function r = residuals (theta, traces, atol)
  global evaluations
  evaluations += 1;
  names = {"R1", "l1", "R2", "beta", "alpha1", "alpha2", "beta1", "beta2"};
  p = struct ("l2", 58.2e-6, "m", 0.053, "g", 9.81);  # fixed (Table 1)
  for j = 1:8 p.(names{j}) = exp (theta(j)); endfor
  r = [];
  for k = 1:numel (traces)
    X = simulate (p, traces{k}, atol);
    r = [r; (X(traces{k}.rows.i1, 1) - traces{k}.data.i1) / 0.05;
            (X(traces{k}.rows.z, 3) - traces{k}.data.z) / 0.001];
  endfor
endfunction

args = argv ();
if (numel (args) != 5)
  fprintf (stderr, "usage: identify_octave.m TRACE_120 TRACE_170 ATOL MAGLEV_THETA MAX_ITER\n");
  exit (2);
endif
global evaluations
traces = {read_trace(args{1}), read_trace(args{2})};
atol = str2double (strsplit (args{3}, ","));
values = str2double (strsplit (args{4}, ","));
max_iter = str2double (args{5});
if (numel (atol) != 4 || any (! (atol > 0)) || numel (values) != 8 || any (! (values > 0))
    || ! (max_iter >= 0))
  fprintf (stderr, "identify_octave: ATOL needs 4 and MAGLEV_THETA 8 positive numbers, MAX_ITER >= 0\n");
  exit (2);
endif
theta_maglev = log (values);
table1 = [10.2, 36.303e-3, 61.277e-6, 0.404, 464e-6, 88e-6, 4.77562, 22.74612];
theta0 = log (table1);
fun = @(theta) residuals (theta, traces, atol);
tic;  r0 = fun (theta0);  seconds = toc;
printf ("octave_evaluation_seconds %.6f\noctave_initial_cost %.6f\n", seconds, 0.5 * sumsq (r0));
rm = fun (theta_maglev);
printf ("octave_maglev_optimum_cost %.6f\n", 0.5 * sumsq (rm));
if (max_iter > 0)
  opts = optimset ("TolFun", 1e-6, "MaxIter", max_iter, "FinDiffRelStep", 1e-3);
  evaluations = 0;
  tic;
  [theta, resnorm, ~, exitflag, output] = lsqnonlin (fun, theta0, theta0 - log (100),
                                                     theta0 + log (100), opts);
  seconds = toc;
  printf ("octave_lsqnonlin_seconds %.6f\noctave_lsqnonlin_iterations %d\n", seconds,
          output.niter);
  printf ("octave_lsqnonlin_evaluations %d\noctave_lsqnonlin_cost %.6f\n", evaluations,
          0.5 * resnorm);
  printf ("octave_lsqnonlin_exitflag %d\n", exitflag);
  printf ("octave_lsqnonlin_theta %s\n", strjoin (arrayfun (@(v) sprintf ("%.9g", exp (v)),
                                                            theta(:).', "UniformOutput", false), ","));
endif
