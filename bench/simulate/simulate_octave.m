## Octave peer for bench/simulate (MATLAB-like): the jumping-ring model of simulate_scipy.py
## (Maximov et al. 2020, eqs 5-7, Table 1, exponential M(z) of eq 12) with Octave's ode45
## (Dormand-Prince 5(4)), RelTol 1e-9, AbsTol 1e-10, the same contact logic: resting on the coil
## until the lifting force i1 i2 M'(z) exceeds m g (event), landing inelastically (event).
##
## Octave 7's ode45 checks events only at its output points (the requested times, or every step
## when tspan has two elements) and places them by LINEAR interpolation between two checks, in
## time and state. Its best honest configuration here: use that check to bracket the event, then
## refine it with fzero on the event function of a fresh ode45 run from the last point before it
## (that run's end point is a step end, accurate to RelTol); the state there restarts the solve.
## Outputs: "trace", the 5 kHz samples over the whole run (events checked at the samples);
## "mean", samples only over the last 6 cycles, reached by a first solve with a two-element
## tspan (events checked at every step). Time of the solve only, best of REPEATS.
##
## usage: octave --no-gui -q simulate_octave.m REPEATS [REFERENCE.csv [DURATION]]  (default 10 s)
## prints "octave_<config>_seconds", "octave_<config>_mean_height" and, with REFERENCE.csv
## (t,i1,z at 5 kHz from simulate_bench), "octave_trace_{i1,z}_max_error".
1;
warning ("off", "integrate_adaptive:unexpected_termination");  # stops at the events are intended

function p = table1 ()
  p = struct ("R1", 10.2, "l1", 36.303e-3, "R2", 61.277e-6, "l2", 58.2e-6, "m", 0.053,
              "beta", 0.404, "g", 9.81, "a1", 464e-6, "a2", 88e-6, "b1", 4.77562,
              "b2", 22.74612, "V", sqrt (2) * 120, "w", 2 * pi * 60);
endfunction

function [M, dM] = mz (p, z)  # eq 12 and its slope
  e1 = p.a1 * exp (-p.b1 * z);  e2 = p.a2 * exp (-p.b2 * z);
  M = e1 + e2;  dM = -p.b1 * e1 - p.b2 * e2;
endfunction

function dx = rhs (t, x, p, flying)  # eqs 5-7, eq 12 inlined; at rest z and dz/dt stay 0
  e1 = p.a1 * exp (-p.b1 * x(3));  e2 = p.a2 * exp (-p.b2 * x(3));
  M = e1 + e2;  dM = -p.b1 * e1 - p.b2 * e2;
  vz = flying * x(4);
  u1 = p.V * cos (p.w * t) - p.R1 * x(1) - dM * vz * x(2);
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
    [~, dM] = mz (p, x(3));
    g = p.m * p.g - x(1) * x(2) * dM;
  endif
endfunction

function [value, terminal, direction] = event (t, x, p, flying)
  value = contact (x, p, flying);  terminal = 1;  direction = -1;
endfunction

function [te, xe] = refine_event (f, t0, x0, t_est, p, flying, opts, duration)
  ## the event after t0 (state x0 known there), near ode45's linear estimate t_est: bracketed
  ## by stepping on from t_est, then fzero to 1e-14 s; xe is the end of an ode45 run to te
  g = @(tau) contact (ode45 (f, [t0 tau], x0, opts).y(:, end), p, flying);
  g0 = contact (x0, p, flying);
  t1 = t_est;
  while (sign (g (t1)) == sign (g0) && t1 < duration)
    t1 = min (t1 + (t_est - t0), duration);
  endwhile
  te = fzero (g, [t0 + (t_est - t0) * 1e-3, t1], optimset ("TolX", 1e-14));
  xe = ode45 (f, [t0 te], x0, opts).y(:, end);
endfunction

## From rest at t = 0 to `duration`, the samples at t_out (rows t, i1, i2, z, v). A gap of more
## than 2 sample spacings before the next sample is solved with a two-element tspan (events
## checked at every step end), the samples with tspan = the sample times (checked there).
function out = simulate (p, duration, t_out)
  base = odeset ("RelTol", 1e-9, "AbsTol", 1e-10);
  spacing = t_out(2) - t_out(1);
  t = 0;  x = zeros (4, 1);  flying = false;  out = zeros (0, 5);
  if (t_out(1) == 0) out = [0, x.']; endif
  while (t < duration)
    f = @(tt, xx) rhs (tt, xx, p, flying);
    opts = odeset (base, "Events", @(tt, xx) event (tt, xx, p, flying));
    ahead = t_out(t_out > t);
    gap = isempty (ahead) || ahead(1) - t > 2 * spacing;
    if (gap)
      t_end = duration;
      if (! isempty (ahead)) t_end = ahead(1); endif
      tspan = [t, t_end];
    else
      tspan = [t; ahead];
    endif
    [tt, xx, te] = ode45 (f, tspan, x, opts);
    if (tt(end) >= tspan(end))  # reached the end of tspan: no event
      if (gap)  # the step ends are no samples; the end is (ahead(1) or the duration)
        t = tspan(end);  x = xx(end, :).';
        if (t < duration || ismember (t, t_out)) out = [out; t, x.']; endif
      else
        out = [out; tt(2:end), xx(2:end, :)];
        t = tt(end);  x = xx(end, :).';
      endif
      continue;
    endif
    ## ode45's last row is its linear event estimate; the rows before it are the checks
    before = find (tt < te(end), 1, "last");
    if (! gap) out = [out; tt(2:before), xx(2:before, :)]; endif
    [t, x] = refine_event (f, tt(before), xx(before, :).', te(end), p, flying, base, duration);
    if (flying)  # inelastic landing; lifts again at once if the force exceeds m g
      x(3) = 0;  x(4) = 0;
      [~, dM0] = mz (p, 0);
      flying = x(1) * x(2) * dM0 > p.m * p.g;
    else
      x(4) = 0;  flying = true;
    endif
  endwhile
endfunction

args = argv ();
if (numel (args) < 1 || ! (str2double (args{1}) >= 1))
  fprintf (stderr, "usage: simulate_octave.m REPEATS [REFERENCE.csv [DURATION]]\n");
  exit (2);
endif
repeats = str2double (args{1});
p = table1 ();
duration = 10;  rate = 5000;  window = 6 / 60;
if (numel (args) > 2) duration = str2double (args{3}); endif  # a shorter run, for profiling
t_trace = (0:round (duration * rate)).' / rate;
t_mean = linspace (duration - window, duration, 6 * 400 + 1).';
configs = {"trace", t_trace; "mean", t_mean};
for c = 1:rows (configs)
  best = Inf;
  for r = 1:repeats
    tic;
    out = simulate (p, duration, configs{c, 2});
    best = min (best, toc);
  endfor
  keep = out(:, 1) >= duration - window - 1e-12;
  mean_height = trapz (out(keep, 1), out(keep, 4)) / window;
  printf ("octave_%s_seconds %.6f\noctave_%s_mean_height %.13f\n", configs{c, 1}, best,
          configs{c, 1}, mean_height);
  if (c == 1 && numel (args) > 1)
    ref = dlmread (args{2}, ",");
    n = min (rows (ref), rows (out));
    if (max (abs (ref(1:n, 1) - out(1:n, 1))) > 1e-12) error ("sample times differ"); endif
    printf ("octave_trace_i1_max_error %.3e\noctave_trace_z_max_error %.3e\n",
            max (abs (out(1:n, 2) - ref(1:n, 2))), max (abs (out(1:n, 4) - ref(1:n, 3))));
  endif
endfor
