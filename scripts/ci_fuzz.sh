#!/usr/bin/env bash
# Builds the libFuzzer harnesses (tests/fuzz: gains header, .eng and .rse motors, .ork designs,
# airframe and scenario
# TOML, --set values, the three log formats) with clang under AddressSanitizer and
# UndefinedBehaviorSanitizer (float-cast-overflow included, every report fatal) and runs each for
# TVC_FUZZ_SECONDS seconds (default 25) from a seed corpus made of data/ and tests/ files. A crash,
# a hang (an input running over 10 s), a leak, an out-of-memory or any sanitizer report fails the
# job; the input that did it is kept in <build>/artifacts. Prints the executions of every harness.
# Usage: scripts/ci_fuzz.sh [HARNESS...]   (TVC_FUZZ_BUILD_DIR, default build-fuzz; TVC_FUZZ_JOBS
# harnesses at a time, default 1)
set -euo pipefail
cd "$(dirname "$0")/.."
secs=${TVC_FUZZ_SECONDS:-25}
build=${TVC_FUZZ_BUILD_DIR:-build-fuzz}
harnesses=("$@")
((${#harnesses[@]})) || harnesses=(gains_header rasp rse ork airframe scenario set log_tvc log_altos log_csv)

san="-fsanitize=address,undefined,float-cast-overflow -fno-sanitize=vptr -fno-sanitize-recover=all"
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Debug -DCMAKE_C_COMPILER=clang-14 \
  -DCMAKE_CXX_COMPILER=clang++-14 -DTVC_BUILD_TESTS=OFF -DTVC_BUILD_BENCHMARKS=OFF \
  -DTVC_BUILD_FUZZERS=ON -DCMAKE_CXX_FLAGS="-O1 -g -fno-omit-frame-pointer $san -fsanitize=fuzzer-no-link" \
  -DCMAKE_C_FLAGS="-O1 -g $san" -DCMAKE_EXE_LINKER_FLAGS="$san" >/dev/null
targets=()
for h in "${harnesses[@]}"; do targets+=("fuzz_$h"); done
cmake --build "$build" -j "$(nproc)" --target "${targets[@]}" >"$build/build.log" 2>&1 ||
  { tail -40 "$build/build.log"; exit 1; }

# Seeds: the project's own files of each format, and hand-written ones for --set and --columns.
seeds=$build/seeds
rm -rf "$seeds"
mkdir -p "$seeds"/{gains_header,rasp,rse,ork,airframe,scenario,set,log_tvc,log_altos,log_csv}
cp firmware/reference/tvc_gains.h "$seeds/gains_header/reference.h"
cp firmware/generated/tvc_gains.h "$seeds/gains_header/generated.h"
# Seeds of a motor's size: OpenRocket's 360 kB library (tests/data/motors) would set libFuzzer's
# input length and slow every execution a hundredfold.
for f in data/motors/*.eng tests/data/motors/*.eng; do
  if (($(stat -c %s "$f") <= 65536)); then cp "$f" "$seeds/rasp/"; fi
done
cp tests/data/motors/*.rse "$seeds/rse/"
# The two OpenRocket designs without their stored flight data (which makes them 1 MB), as bare
# XML and zipped, within the inputs' 64 kB.
/usr/bin/python3 - "$seeds/ork" tests/data/openrocket/*.ork <<'PY'
import pathlib, re, sys, zipfile
out = pathlib.Path(sys.argv[1])
for f in sys.argv[2:]:
    xml = zipfile.ZipFile(f).read("rocket.ork").decode()
    xml = re.sub(r"<databranch.*?</databranch>", "", xml, flags=re.S)
    stem = pathlib.Path(f).stem
    (out / (stem + ".xml")).write_text(xml)
    with zipfile.ZipFile(out / (stem + ".ork"), "w", zipfile.ZIP_DEFLATED) as z:
        z.writestr("rocket.ork", xml)
    if stem == "simple_model_rocket":
        # The paths of stated drag coefficients and per-part finishes.
        edited = xml.replace("<nosecone>", "<nosecone><overridecd>0.1</overridecd>", 1)
        edited = edited.replace("<bodytube>", "<bodytube><overridecd>0.2</overridecd>"
                                "<overridesubcomponentscd>true</overridesubcomponentscd>", 1)
        edited = edited.replace("<stage>", "<stage><overridecd>0.05</overridecd>", 1)
        edited = edited.replace("<trapezoidfinset>", "<trapezoidfinset><finish>rough</finish>", 1)
        (out / "overrides.xml").write_text(edited)
PY
cp data/airframes/*.toml "$seeds/airframe/"
# The geometry estimate with stretches of their own finish and stated coefficients.
{
  sed '/^cd = /d' data/airframes/default.toml
  printf '\n[[body_sections]]\nfrom_m = 0\nto_m = 0.25\ncd = 0.05\n'
  printf '\n[[body_sections]]\nfrom_m = 0.25\nto_m = 1.45\nsurface_roughness_m = 150e-6\n'
} >"$seeds/airframe/sections.toml"
cp data/scenarios/*.toml "$seeds/scenario/"
printf '\0aero.cd=0.5\nmass.mass_kg=2.5\n' >"$seeds/set/airframe"
printf '\0aero.cd_mach=[[0, 0.45], [0.8, 0.5]]\ntuning.kp=[1, 500]\nname=x\n' >"$seeds/set/curve"
printf '\1wind.speed_mps=[0, 8]\nsensors.baro_rate_hz=1e100\n' >"$seeds/set/scenario"
printf '\1thrust.scale_sigma=0.02\nrail.tilt_deg=[0, 5]\nnominal=true\n' >"$seeds/set/spreads"
cp tests/tuner/data/own_log.csv "$seeds/log_tvc/"
cp tests/tuner/data/altos_telemetrum.csv "$seeds/log_altos/"
{
  echo "time=t_ms:ms,altitude=alt_ft:ft,vertical_speed=vz_fps:fps,axial_accel=ax_g:g"
  cat tests/tuner/data/generic.csv
} >"$seeds/log_csv/generic.csv"

mkdir -p "$build/corpus" "$build/artifacts"

# One harness's run: its log, and a summary line with its figures (and the report's lines when it
# failed) in $build/fuzz_<h>.summary; returns the fuzzer's status.
run_one() {
  local h=$1 corpus=$build/corpus/$1 log=$build/fuzz_$1.log summary=$build/fuzz_$1.summary status
  mkdir -p "$corpus"
  set +e
  "$build/tests/fuzz/fuzz_$h" "$corpus" "$seeds/$h" -max_total_time="$secs" -timeout=10 \
    -rss_limit_mb=2048 -max_len=65536 -print_final_stats=1 \
    -artifact_prefix="$build/artifacts/$h-" >"$log" 2>&1
  status=$?
  set -e
  local execs per_s cov
  execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo '?')
  per_s=$(grep -o 'exec/s: *[0-9]*' "$log" | tail -1 | grep -o '[0-9]*$' || echo '?')
  cov=$(grep -o 'cov: [0-9]*' "$log" | tail -1 | grep -o '[0-9]*$' || echo '?')
  printf 'fuzz %-13s %9s executions in %s s (%s/s), coverage %s, corpus %d inputs: %s\n' "$h" \
    "$execs" "$secs" "$per_s" "$cov" "$(ls "$corpus" | wc -l)" \
    "$([[ $status -eq 0 ]] && echo 'no crash, hang or sanitizer report' || echo "FAILED (exit $status)")" \
    >"$summary"
  if ((status != 0)); then
    grep -E "ERROR|runtime error|SUMMARY|Test unit written" "$log" | head -20 >>"$summary"
  fi
  return "$status"
}

# TVC_FUZZ_JOBS harnesses at a time (default 1: one core each); summaries in harness order.
jobs=${TVC_FUZZ_JOBS:-1}
running=0
for h in "${harnesses[@]}"; do
  run_one "$h" &
  running=$((running + 1))
  if ((running >= jobs)); then
    wait -n || true
    running=$((running - 1))
  fi
done
wait || true
rc=0
for h in "${harnesses[@]}"; do
  cat "$build/fuzz_$h.summary"
  grep -q 'no crash, hang or sanitizer report' "$build/fuzz_$h.summary" || rc=1
done
exit $rc
