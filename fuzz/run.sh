#!/usr/bin/env bash
# Seed the corpora from the shipped cases and run the fuzz targets on one job.
#   fuzz/run.sh [SECONDS_CASE_SOLVE] [SECONDS_UNITS]
# Needs cargo-fuzz (`cargo install cargo-fuzz --locked`); uses the stable toolchain with
# RUSTC_BOOTSTRAP=1 for the nightly-only sanitizer flags.
set -euo pipefail
cd "$(dirname "$0")/.."
T_CASE=${1:-600}
T_UNITS=${2:-60}
export RUSTC_BOOTSTRAP=1
# One thread: the machine is shared, and the SBT assembly would otherwise use every core.
export RAYON_NUM_THREADS=1

mkdir -p fuzz/corpus/case_solve fuzz/corpus/units
cp cases/*.toml fuzz/corpus/case_solve/
# A polyline case: the CSV follows the NUL byte (see flexhelix_cli::fuzz::split_input).
{
  printf '[filament]\nshape = "polyline"\npoints = "p.csv"\nfilament_radius = "0.01 um"\n'
  printf '[elasticity]\nbending_stiffness = "1e-24 N m^2"\n[fluid]\nviscosity = "1 mPa s"\n'
  printf '[load]\nkind = "rotation"\nangular_velocity = "100 Hz"\n[hydrodynamics]\nsegments = 12\n'
  printf '\0x_um,y_um,z_um\n0,0,0\n1,0,0\n1,1,0\n1,1,1\n'
} > fuzz/corpus/case_solve/polyline-seed
i=0
for q in "0.22 um" "-2.4um" "1e-24 N m^2" "1 mPa s" "100 Hz" "5e-25 C m/V" "10 mT" "3.5 pN um^2" \
         "1 kg m^-1 s^-1" "2 rpm" "1e400 m" "nan" "1 m/s/s" "7 G" "1 µm" ".5 cP"; do
  printf '\001%s' "$q" > "fuzz/corpus/units/seed-$i"
  i=$((i + 1))
done

common=(-s none --jobs 1)
cargo fuzz run "${common[@]}" case_solve fuzz/corpus/case_solve -- \
  -max_total_time="$T_CASE" -max_len=4096 -timeout=10 -rss_limit_mb=2048 -print_final_stats=1
cargo fuzz run "${common[@]}" units fuzz/corpus/units -- \
  -max_total_time="$T_UNITS" -max_len=256 -timeout=5 -print_final_stats=1
