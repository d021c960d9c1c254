#!/usr/bin/env bash
# Teensy 4.1 build of the flight software without PlatformIO or Teensyduino: compiles the Teensy 4
# core, the Arduino libraries firmware/teensy uses and the flight software (firmware/src and
# firmware/teensy/src) with the flags Teensyduino passes, links build-teensy/tvc_teensy41.elf with
# the core's cores/teensy4/imxrt1062_t41.ld, writes the .hex and prints the flash and RAM use.
# Then the hardware-in-the-loop image beside it, build-teensy/tvc_teensy41_hil.elf and .hex: the
# same objects with firmware/teensy/hil/main.cpp in place of firmware/teensy/src/main.cpp (the
# flight image's link is the same with or without it).
#
#   scripts/teensy_build.sh [SDK_DIR]
#
# SDK_DIR holds cores/teensy4 and libraries/<name> (the layout of ../shared/teensy-sdk and of
# PlatformIO's framework-arduinoteensy package; libraries missing there are also looked for in
# firmware/teensy/.pio/libdeps/teensy41 and ~/Arduino/libraries). Without an argument: the
# first of ../shared/teensy-sdk (next to the repository or its main git worktree), ~/.platformio/packages/
# framework-arduinoteensy and Teensyduino's ~/.arduino15/packages/teensy/hardware/avr/* that
# exists; none: the build is skipped (exit 0, one line saying so). An SDK_DIR given but unusable:
# exit 2.
#
# Project code (firmware/) is compiled with -Wall -Wextra -Wshadow -Wdouble-promotion and the SDK
# as system headers: any warning in it fails the build. Warnings inside the SDK's own sources are
# counted and printed, not fixed (they are upstream's). TVC_GAINS_DIR builds against another
# tvc_gains.h directory; TVC_TEENSY_BUILD_DIR moves the output (default build-teensy).
set -euo pipefail
cd "$(dirname "$0")/.."
repo=$PWD
out="${TVC_TEENSY_BUILD_DIR:-build-teensy}"
gains="${TVC_GAINS_DIR:-$repo/firmware/generated}"
gains=$(cd "$gains" && pwd)
[[ -f "$gains/tvc_gains.h" ]] || { echo "teensy_build: $gains/tvc_gains.h: no such file" >&2; exit 2; }
# The header's hash (docs/FORMATS.md, "The header's hash"): the first 16 hex digits of the SHA-256
# of its bytes, compiled into firmware/src/gains_tag.cpp as "TVCHDR:<hash>" (boot banner, log
# header, tvc-tune preflight --image).
gains_hash=$(sha256sum "$gains/tvc_gains.h" | cut -c1-16)

sdk=""
if (($# >= 1)); then
  if [[ ! -f "$1/cores/teensy4/imxrt1062_t41.ld" ]]; then
    echo "teensy_build: $1: no cores/teensy4/imxrt1062_t41.ld (not a Teensy 4 SDK)" >&2
    exit 2
  fi
  sdk=$(cd "$1" && pwd)
else
  # Next to the repository, or next to the main checkout when this is a git worktree.
  common=$(git rev-parse --path-format=absolute --git-common-dir 2>/dev/null || echo "$repo/.git")
  for cand in "$repo/../shared/teensy-sdk" "$(dirname "$common")/../shared/teensy-sdk" "$HOME/.platformio/packages/framework-arduinoteensy" \
      "$HOME"/.arduino15/packages/teensy/hardware/avr/*; do
    if [[ -f "$cand/cores/teensy4/imxrt1062_t41.ld" ]]; then
      sdk=$(cd "$cand" && pwd)
      break
    fi
  done
  if [[ -z "$sdk" ]]; then
    echo "teensy_build: skipped: no Teensy 4 SDK found (../shared/teensy-sdk, PlatformIO or" \
      "Teensyduino); pass SDK_DIR to build"
    exit 0
  fi
fi
for tool in arm-none-eabi-gcc arm-none-eabi-g++ arm-none-eabi-objcopy arm-none-eabi-size; do
  command -v "$tool" >/dev/null || { echo "teensy_build: $tool not found (scripts/setup.sh)" >&2; exit 2; }
done

# Libraries, by folder name, and where to look for each.
libs=(Wire SPI SdFat Adafruit_BusIO Adafruit_Sensor Adafruit_BNO055 Adafruit_BMP3XX)
lib_roots=("$sdk/libraries" "$repo/firmware/teensy/.pio/libdeps/teensy41" "$HOME/Arduino/libraries")
declare -A lib_dir=()
for lib in "${libs[@]}"; do
  for root in "${lib_roots[@]}"; do
    # PlatformIO names folders after the library's display name ("Adafruit BNO055").
    for name in "$lib" "${lib//_/ }"; do
      if [[ -d "$root/$name" ]]; then lib_dir[$lib]="$root/$name"; break 2; fi
    done
  done
  [[ -n "${lib_dir[$lib]:-}" ]] || { echo "teensy_build: library $lib not found under ${lib_roots[*]}" >&2; exit 2; }
done
core="$sdk/cores/teensy4"

cpu=(-mcpu=cortex-m7 -mthumb -mfpu=fpv5-d16 -mfloat-abi=hard)
defs=(-D__IMXRT1062__ -DTEENSYDUINO=159 -DARDUINO=10813 -DF_CPU=600000000 -DARDUINO_TEENSY41
      -DUSB_SERIAL -DLAYOUT_US_ENGLISH)
common=("${cpu[@]}" "${defs[@]}" -O2 -g -ffunction-sections -fdata-sections -MMD)
cxx_only=(-std=gnu++17 -fno-exceptions -fno-rtti -fno-threadsafe-statics -felide-constructors)
# Include paths: the core, each library's root and src/ (SdFat), utility/ folders.
inc=(-I"$core")
for lib in "${libs[@]}"; do
  d=${lib_dir[$lib]}
  inc+=(-I"$d")
  [[ -d "$d/src" ]] && inc+=(-I"$d/src")
  [[ -d "$d/utility" ]] && inc+=(-I"$d/utility")
done
sys_inc=()
for f in "${inc[@]}"; do sys_inc+=(-isystem "${f#-I}"); done
project_inc=(-I"$repo/firmware/include" -I"$gains")
warn=(-Wall -Wextra -Wshadow -Wdouble-promotion -Wno-psabi)

rm -rf "$out/obj" && mkdir -p "$out/obj/core" "$out/obj/lib" "$out/obj/project" "$out/obj/hil" "$out/log"

# One line per compile: kind|source|object. kind: sdk (as Teensyduino builds it) or project.
jobs_file="$out/compile.list"
: >"$jobs_file"
add() {  # kind dir source...
  local kind=$1 dir=$2
  shift 2
  local src rel
  for src in "$@"; do
    rel=${src#/}
    echo "$kind|$src|$out/obj/$dir/${rel//\//_}.o" >>"$jobs_file"
  done
}
mapfile -t core_src < <(find "$core" -maxdepth 1 \( -name '*.c' -o -name '*.cpp' -o -name '*.S' \) | sort)
add sdk core "${core_src[@]}"
for lib in "${libs[@]}"; do
  d=${lib_dir[$lib]}
  # Kinetis (Teensy 3) and other boards' drivers are #if'd out on the i.MX RT; compiled anyway.
  mapfile -t lib_src < <(find "$d" \( -path '*/examples' -o -path '*/extras' -o -path '*/test*' \) \
    -prune -o \( -name '*.c' -o -name '*.cpp' \) -print | sort)
  add sdk lib "${lib_src[@]}"
done
mapfile -t project_src < <(find "$repo/firmware/src" "$repo/firmware/teensy/src" -name '*.cpp' | sort)
add project project "${project_src[@]}"
mapfile -t hil_src < <(find "$repo/firmware/teensy/hil" -name '*.cpp' | sort)
add project hil "${hil_src[@]}"

launcher=()
command -v ccache >/dev/null && launcher=(ccache)
export out repo gains_hash
compile_one() {
  IFS='|' read -r kind src obj <<<"$1"
  local log="$obj.log"
  local -a flags
  case "$src" in
    *.c) tool=arm-none-eabi-gcc; flags=("${common[@]}") ;;
    *.S) tool=arm-none-eabi-gcc; flags=("${common[@]}" -x assembler-with-cpp) ;;
    *) tool=arm-none-eabi-g++; flags=("${common[@]}" "${cxx_only[@]}") ;;
  esac
  if [[ $kind == project ]]; then
    flags+=("${warn[@]}" "${project_inc[@]}" "${sys_inc[@]}")
    [[ $src == */firmware/src/gains_tag.cpp ]] && flags+=("-DTVC_GAINS_HASH=\"$gains_hash\"")
  else
    [[ $src == *.cpp ]] && flags+=(-fpermissive -Wno-error=narrowing)
    flags+=(-Wall "${inc[@]}")
  fi
  if ! "${launcher[@]}" "$tool" "${flags[@]}" -c "$src" -o "$obj" 2>"$log"; then
    echo "teensy_build: compile failed: $src" >&2
    cat "$log" >&2
    return 1
  fi
}
# xargs runs the function through bash: hand it the arrays as declarations.
export -f compile_one
decls=$(declare -p common cxx_only warn project_inc sys_inc inc launcher)
export decls
jobs=${TVC_TEENSY_JOBS:-2}
if ! xargs -P "$jobs" -I{} bash -c 'eval "$decls"; compile_one "$1"' _ {} <"$jobs_file"; then
  echo "teensy_build: compile errors above" >&2
  exit 1
fi

# Warnings: project code must have none.
count_warnings() {  # kind
  local n=0 obj c
  while IFS='|' read -r kind _ obj; do
    [[ $kind == "$1" ]] || continue
    c=$(grep -c 'warning:' "$obj.log" || true)
    n=$((n + c))
  done <"$jobs_file"
  echo "$n"
}
project_warnings=$(count_warnings project)
sdk_warnings=$(count_warnings sdk)
if ((project_warnings > 0)); then
  echo "teensy_build: $project_warnings warning(s) in project code:" >&2
  while IFS='|' read -r kind _ obj; do
    [[ $kind == project ]] && cat "$obj.log" >&2
  done <"$jobs_file"
  exit 1
fi

# Link: the core and libraries as archives (only what is referenced is pulled in), the project's
# objects directly; Teensyduino's link line less its CMSIS-DSP library (nothing here uses it).
rm -f "$out/libteensy_core.a" "$out/libteensy_libs.a"
arm-none-eabi-ar rcs "$out/libteensy_core.a" "$out"/obj/core/*.o
arm-none-eabi-ar rcs "$out/libteensy_libs.a" "$out"/obj/lib/*.o
elf="$out/tvc_teensy41.elf"
arm-none-eabi-gcc "${cpu[@]}" -O2 -Wl,--gc-sections,--relax -T"$core/imxrt1062_t41.ld" \
  -Wl,-Map="$out/tvc_teensy41.map" -o "$elf" "$out"/obj/project/*.o \
  -Wl,--start-group "$out/libteensy_libs.a" "$out/libteensy_core.a" -Wl,--end-group -lm -lstdc++
arm-none-eabi-objcopy -O ihex -R .eeprom "$elf" "$out/tvc_teensy41.hex"
# The HIL image: the portable objects and the HIL main, without the flight main.
hil_elf="$out/tvc_teensy41_hil.elf"
hil_objs=()
for o in "$out"/obj/project/*.o; do
  [[ $o == *_firmware_teensy_src_main.cpp.o ]] || hil_objs+=("$o")
done
arm-none-eabi-gcc "${cpu[@]}" -O2 -Wl,--gc-sections,--relax -T"$core/imxrt1062_t41.ld" \
  -Wl,-Map="$out/tvc_teensy41_hil.map" -o "$hil_elf" "${hil_objs[@]}" "$out"/obj/hil/*.o \
  -Wl,--start-group "$out/libteensy_libs.a" "$out/libteensy_core.a" -Wl,--end-group -lm -lstdc++
arm-none-eabi-objcopy -O ihex -R .eeprom "$hil_elf" "$out/tvc_teensy41_hil.hex"

# The flight software must not use the heap or exceptions: the portable objects reference none
# of it; the glue (main.cpp) allocates nothing (it still references operator delete through the
# libraries' virtual destructors, never called on its static objects). The core and the
# libraries do allocate (USB buffers, SdFat's FsNew).
forbidden='^(malloc|free|calloc|realloc|_malloc_r|_free_r|_Znw.*|_Zna.*|_Zdl.*|_Zda.*|__cxa_throw)$'
alloc='^(malloc|calloc|realloc|_malloc_r|_Znw.*|_Zna.*|__cxa_throw)$'
bad=""
for o in "$out"/obj/project/*.o "$out"/obj/hil/*.o; do
  pattern=$forbidden
  [[ $o == *_firmware_teensy_src_* || $o == *_firmware_teensy_hil_* ]] && pattern=$alloc
  b=$(arm-none-eabi-nm -u "$o" | awk '{print $NF}' | grep -E "$pattern" || true)
  [[ -z "$b" ]] || bad+="${o##*/}: $(echo $b)"$'\n'
done
if [[ -n "$bad" ]]; then
  echo "teensy_build: the flight software uses the heap or exceptions:" >&2
  printf '%s' "$bad" >&2
  exit 1
fi

# Flash and RAM use as Teensyduino's teensy_size reports them: FLASH = everything placed in the
# FlexSPI flash (boot headers, code, read-only data, the image of the ITCM code and of .data);
# RAM1 (512 kB tightly coupled) = the ITCM code rounded up to its 32 kB banks + .data + .bss;
# RAM2 (512 kB OCRAM) = .bss.dma.
pct() { awk -v a="$1" -v b="$2" 'BEGIN {print 100 * a / b}'; }
print_size() {  # ELF HEX LABEL
  local sections
  sections=$(arm-none-eabi-size -A "$1")
  sec() { awk -v n="$1" '$1 == n {s += $2} END {print s + 0}' <<<"$sections"; }
  local in_flash itcm data bss dma itcm_blocks flash ram1
  in_flash=$(awk '$1 ~ /^\.text\./ && $1 != ".text.itcm" && $3 >= 1610612736 && $3 < 1879048192 \
    {s += $2} END {print s + 0}' <<<"$sections")
  itcm=$(( $(sec .text.itcm) + $(sec .fini) + $(sec .ARM.exidx) ))
  data=$(sec .data)
  bss=$(sec .bss)
  dma=$(sec .bss.dma)
  itcm_blocks=$(( (itcm + 32767) / 32768 ))
  flash=$(( in_flash + itcm + data ))
  ram1=$(( itcm_blocks * 32768 + data + bss ))
  printf 'teensy_build: %s%s and %s\n' "$3" "$1" "$2"
  printf 'teensy_build: %sFLASH %7d B of 8126464 (%.1f %%): headers and flash code %d, ITCM code %d, data %d\n' \
    "$3" "$flash" "$(pct "$flash" 8126464)" "$in_flash" "$itcm" "$data"
  printf 'teensy_build: %sRAM1  %7d B of  524288 (%.1f %%): ITCM %d (%d x 32 kB), data %d, bss %d\n' \
    "$3" "$ram1" "$(pct "$ram1" 524288)" "$itcm" "$itcm_blocks" "$data" "$bss"
  printf 'teensy_build: %sRAM2  %7d B of  524288 (%.1f %%): DMA buffers\n' \
    "$3" "$dma" "$(pct "$dma" 524288)"
}
printf 'teensy_build: SDK %s\n' "$sdk"
printf 'teensy_build: gains header %s/tvc_gains.h, hash %s\n' "$gains" "$gains_hash"
print_size "$elf" "$out/tvc_teensy41.hex" ""
print_size "$hil_elf" "$out/tvc_teensy41_hil.hex" "HIL image: "
printf 'teensy_build: warnings: %d in project code, %d in the SDK sources\n' \
  "$project_warnings" "$sdk_warnings"
