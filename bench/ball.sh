#!/usr/bin/env bash
# Writes the stand-in for the thesis's BALL to standard output as OFF: a
# 38 x 21 UV sphere (762 vertices, 1520 faces, the thesis's counts; it does
# not give the shape), for bench/thesis_experiment.sh and bench/figures.sh.
set -euo pipefail
awk 'BEGIN {
  S = 38; T = 21; pi = atan2(0, -1);
  print "OFF"; print S * (T - 1) + 2, 2 * S * (T - 1), 0;
  print 0, 0, 1;
  for (i = 1; i < T; i++) for (j = 0; j < S; j++) {
    th = pi * i / T; ph = 2 * pi * j / S;
    printf "%.9f %.9f %.9f\n", sin(th) * cos(ph), sin(th) * sin(ph), cos(th) }
  print 0, 0, -1;
  south = S * (T - 1) + 1;
  for (j = 0; j < S; j++) print 3, 0, 1 + j, 1 + (j + 1) % S;
  for (i = 1; i + 1 < T; i++) for (j = 0; j < S; j++) {
    a = 1 + (i - 1) * S + j; b = 1 + i * S + j; c = 1 + i * S + (j + 1) % S; d = 1 + (i - 1) * S + (j + 1) % S;
    print 3, a, b, c; print 3, a, c, d }
  for (j = 0; j < S; j++) print 3, 1 + (T - 2) * S + j, south, 1 + (T - 2) * S + (j + 1) % S;
}'
