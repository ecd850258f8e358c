#!/usr/bin/env bash
# `plumb correct` on the same 1,000,000-row log as LAS and as CSV, side by
# side in one run (docs/performance.md, "LAS against CSV").
#
#   bench/run_las_vs_csv.sh [BUILD_DIR] [WORK_DIR]
#     BUILD_DIR  holds the plumb executable (default: build)
#     WORK_DIR   scratch files, about 1 GB (default: /tmp/plumb-las-vs-csv)
#   Environment: ROWS (1000000), RUNS timed runs per command (5).
#
# Makes, once: survey.csv (plumb simulate survey, ROWS frames 1 cm apart, one
# raw sample each), then from it with awk two files holding the same text
# values: log.csv (md,gx,gy,gz,bx,by,bz) and log.las (LAS 2.0, DEPT and
# GX..BZ in m/s2 and nT), and table.json (simulate stand + calibrate). Times
#   plumb correct table.json log.csv -o out.csv    (CSV in, CSV out)
#   plumb correct table.json log.las -o out.las    (LAS in, LAS out)
#   plumb correct table.json log.las -o out2.csv   (LAS in, CSV out)
# with hyperfine (or RUNS runs of /usr/bin/time without it) and prints a
# Markdown table: wall time (median, best), CPU, rows/s, input MB/s, peak RSS,
# and each LAS command's median over the CSV command's median.
set -euo pipefail

build=${1:-build}
work=${2:-/tmp/plumb-las-vs-csv}
rows=${ROWS:-1000000}
runs=${RUNS:-5}
plumb=$(cd "$build" && pwd)/plumb
[[ -x $plumb ]] || { echo "run_las_vs_csv: no executable $plumb (build target plumb_cli)" >&2; exit 2; }
[[ -x /usr/bin/time ]] || { echo "run_las_vs_csv: needs /usr/bin/time (Debian package time)" >&2; exit 2; }
mkdir -p "$work"
cd "$work"

length=$(awk -v n="$rows" 'BEGIN { printf "%.2f", (n - 1) / 100 }')
plan="simulate survey --seed 1 --md-step 0.01 --length $length --samples 1"
if [[ ! -f log.las || "$(cat log.plan 2>/dev/null)" != "$plan" ]]; then
  echo "generating: plumb $plan" >&2
  rm -f log.plan
  "$plumb" $plan -o survey.csv
  # Columns of survey.csv: md,t,gx,gy,gz,bx,by,bz,set_inc,set_tf,set_azi.
  awk -F, -v csv=log.csv -v las=log.las '
    /^#/ { next }
    !header { header = 1; print "md,gx,gy,gz,bx,by,bz" > csv; next }
    { n++; md[n] = $1; line[n] = $3 " " $4 " " $5 " " $6 " " $7 " " $8
      print $1 "," $3 "," $4 "," $5 "," $6 "," $7 "," $8 > csv }
    END {
      print "~Version information" > las
      print " VERS.   2.0 : CWLS LOG ASCII STANDARD - VERSION 2.0" > las
      print " WRAP.   NO  : ONE LINE PER DEPTH STEP" > las
      print "~Well information" > las
      print " STRT.m " md[1] " : START DEPTH" > las
      print " STOP.m " md[n] " : STOP DEPTH" > las
      print " STEP.m 0.01 : STEP" > las
      print " NULL.   -999.25 : NULL VALUE" > las
      print " WELL.   BENCH : WELL" > las
      print "~Curve information" > las
      print " DEPT.m : measured depth" > las
      print " GX.m/s2 : accelerometer x" > las; print " GY.m/s2 : accelerometer y" > las
      print " GZ.m/s2 : accelerometer z" > las
      print " BX.nT : magnetometer x" > las; print " BY.nT : magnetometer y" > las
      print " BZ.nT : magnetometer z" > las
      print "~A" > las
      for (i = 1; i <= n; i++) print md[i] " " line[i] > las
    }' survey.csv
  rm -f survey.csv
  echo "$plan" >log.plan
fi
if [[ ! -f table.json ]]; then
  "$plumb" simulate stand --seed 1 -o stand.csv
  "$plumb" calibrate stand.csv -o table.json >/dev/null
fi

names=(csv_to_csv las_to_las las_to_csv)
inputs=(log.csv log.las log.las)
outs=(out.csv out.las out2.csv)
echo "| command | wall s, median ($runs runs) | wall s, best | CPU s (mean) | rows/s (median) | input MB/s (median) | peak RSS MB | median / CSV's |"
echo "|---|---|---|---|---|---|---|---|"
csv_median=
for i in "${!names[@]}"; do
  cmd="$plumb correct table.json ${inputs[$i]} --method spline -o ${outs[$i]}"
  bytes=$(stat -c %s "${inputs[$i]}")
  if command -v hyperfine >/dev/null; then
    hyperfine --style none --warmup 1 --runs "$runs" --prepare "rm -f ${outs[$i]}" \
      --export-csv "time_${names[$i]}.csv" "$cmd" >/dev/null 2>&1
    # columns: command,mean,stddev,median,user,system,min,max
    read -r median cpu best < <(awk -F, 'NR == 2 { print $4, $5 + $6, $7 }' "time_${names[$i]}.csv")
  else
    : >"time_${names[$i]}.txt"
    for _ in $(seq "$runs"); do
      rm -f "${outs[$i]}"
      /usr/bin/time -a -o "time_${names[$i]}.txt" -f "%e %U %S" $cmd 2>/dev/null
    done
    read -r median cpu best < <(sort -n "time_${names[$i]}.txt" | awk '{ t[NR] = $1; c += $2 + $3 }
      END { print t[int((NR + 1) / 2)], c / NR, t[1] }')
  fi
  rm -f "${outs[$i]}"
  /usr/bin/time -o "rss_${names[$i]}.txt" -f "%M" $cmd 2>/dev/null
  [[ -z $csv_median ]] && csv_median=$median
  awk -v name="correct ${inputs[$i]} -o ${outs[$i]}" -v m="$median" -v cpu="$cpu" -v best="$best" -v n="$rows" \
    -v b="$bytes" -v rss="$(cat "rss_${names[$i]}.txt")" -v c="$csv_median" \
    'BEGIN { printf "| plumb %s | %.3f | %.3f | %.3f | %.3g | %.1f | %.0f | %.2f |\n",
             name, m, best, cpu, n / m, b / m / 1e6, rss / 1024, m / c }'
done
echo
echo "inputs: log.csv $(stat -c %s log.csv) bytes, log.las $(stat -c %s log.las) bytes, $rows rows; plumb: $plumb"
