#!/usr/bin/env bash
# The peer benchmark: MuJoCo's inverse dynamics with every body's interaction force, on the same
# models, beside kinetostat's per-step cost. Not part of cargo test or CI: run it by hand,
#
#   bash benches/peers/run.sh            # full: ~0.5 s per MuJoCo repeat, criterion as configured
#   QUICK=1 bash benches/peers/run.sh    # a check that everything runs: short MuJoCo runs,
#                                        # only the criterion functions the table needs
#
# Needs the Rust toolchain, python3 (3.11 tested) with venv, a C compiler and access to PyPI.
# It makes a virtual environment (target/peers-venv, or $PEERS_VENV) with the pinned MuJoCo
# wheel, builds benches/peers/mujoco_bench.c against the wheel's libmujoco.so and headers
# (the wheel ships both: mujoco/libmujoco.so.X.Y.Z and mujoco/include/mujoco/*.h), runs it on
# each model, runs kinetostat's criterion benches, and prints the table (also written to
# target/peers/table.md). Numbers mean something only on a quiet machine.
set -euo pipefail
cd "$(dirname "$0")/../.."
ROOT=$PWD

# Pinned: mujoco 3.3.7's wheel holds libmujoco.so.3.3.7 and include/mujoco/*.h itself, which is
# what step 2 links against. (In the 4.x line the mujoco wheel is pure Python and the native
# library comes in a separate package, mujoco-core: another layout, not what this script expects.)
MUJOCO_VERSION=3.3.7
# Pinocchio's wheel (pin) ships libpinocchio and its headers under cmeel.prefix; Eigen's and
# urdfdom's headers come in two header-only cmeel packages beside it.
PINOCCHIO_VERSION=4.1.0
QUICK=${QUICK:-0}
PYTHON=${PYTHON:-python3}
TARGET=${CARGO_TARGET_DIR:-$ROOT/target}
VENV=${PEERS_VENV:-$TARGET/peers-venv}
OUT=$TARGET/peers
MODELS="three_member ur5 chain_4 chain_8 chain_16 chain_32 chain_64"
if [ "$QUICK" = 1 ]; then
  MJ_REPEATS=3 MJ_SECONDS=0.05
else
  MJ_REPEATS=5 MJ_SECONDS=0.5
fi
mkdir -p "$OUT"
say() { printf '\n== %s\n' "$*"; }

# 1. MuJoCo from PyPI, in a virtual environment of its own.
say "MuJoCo $MUJOCO_VERSION in $VENV"
if [ ! -x "$VENV/bin/python" ]; then
  "$PYTHON" -m venv "$VENV"
fi
if [ "$("$VENV/bin/python" -m pip show mujoco 2>/dev/null | sed -n 's/^Version: //p')" != "$MUJOCO_VERSION" ]; then
  "$VENV/bin/python" -m pip install --quiet "mujoco==$MUJOCO_VERSION"
fi
MJDIR=$("$VENV/bin/python" -c 'import importlib.util; print(importlib.util.find_spec("mujoco").submodule_search_locations[0])')
LIB=$(ls "$MJDIR"/libmujoco.so* 2>/dev/null | head -n 1 || true)
if [ -z "$LIB" ] || [ ! -f "$MJDIR/include/mujoco/mujoco.h" ]; then
  echo "run.sh: the mujoco wheel in $MJDIR has no libmujoco.so or no include/mujoco/mujoco.h" >&2
  exit 1
fi
echo "library $LIB, headers $MJDIR/include/mujoco"
say "Pinocchio $PINOCCHIO_VERSION in $VENV"
if [ "$("$VENV/bin/python" -m pip show pin 2>/dev/null | sed -n 's/^Version: //p')" != "$PINOCCHIO_VERSION" ]; then
  "$VENV/bin/python" -m pip install --quiet "pin==$PINOCCHIO_VERSION" cmeel-eigen cmeel-urdfdom-headers
fi
PIN=$("$VENV/bin/python" -c 'import cmeel, sys; print(cmeel.__path__[0] + ".prefix")' 2>/dev/null \
  || ls -d "$VENV"/lib/python3*/site-packages/cmeel.prefix)
if [ ! -f "$PIN/include/pinocchio/algorithm/rnea.hpp" ] || [ ! -d "$PIN/include/eigen3" ]; then
  echo "run.sh: no Pinocchio or Eigen headers under $PIN" >&2
  exit 1
fi
echo "prefix $PIN"

# 2. The C program, linked against the wheel's library, found at run time through the rpath.
say "building $OUT/mujoco_bench"
"${CC:-cc}" -O2 -std=c11 -Wall -Wextra -o "$OUT/mujoco_bench" benches/peers/mujoco_bench.c \
  -I"$MJDIR/include" "$LIB" -Wl,-rpath,"$MJDIR" -lm
# Pinocchio's algorithms from its headers at -O3 (about two minutes to compile on 2 cores),
# with the compile definitions its CMake package exports, less the explicit template
# instantiation (so rnea is inlined and optimised here, not called in the library).
say "building $OUT/pinocchio_bench"
if [ ! -x "$OUT/pinocchio_bench" ] || [ benches/peers/pinocchio_bench.cpp -nt "$OUT/pinocchio_bench" ]; then
  "${CXX:-c++}" -O3 -DNDEBUG -std=c++17 -o "$OUT/pinocchio_bench" benches/peers/pinocchio_bench.cpp \
    -DBOOST_MPL_LIMIT_LIST_SIZE=30 -DBOOST_MPL_LIMIT_VECTOR_SIZE=30 \
    -DBOOST_MPL_CFG_NO_PREPROCESSED_HEADERS -DBOOST_FUSION_INVOKE_MAX_ARITY=12 \
    -DPINOCCHIO_WITH_URDFDOM -DPINOCCHIO_URDFDOM_HEADERS_MAJOR_VERSION=3 \
    -DPINOCCHIO_URDFDOM_HEADERS_MINOR_VERSION=0 -DPINOCCHIO_URDFDOM_HEADERS_PATCH_VERSION=0 \
    -I"$PIN/include" -I"$PIN/include/eigen3" -I"$PIN/include/urdfdom_headers" \
    -I"$PIN/include/urdfdom" -L"$PIN/lib" -lpinocchio_default -lpinocchio_parsers \
    -lurdfdom_model -Wl,-rpath,"$PIN/lib"
fi

# 3. The models: the chains (committed; rewritten only if chains.py changed), and each URDF as
#    MuJoCo compiles it with the reference values it is checked against.
say "models"
"$PYTHON" benches/peers/chains.py --check 2>/dev/null || "$PYTHON" benches/peers/chains.py
"$PYTHON" benches/peers/prepare.py --out "$OUT/mj" --models $MODELS

# 4. MuJoCo, model by model.
CHECK=0
for m in $MODELS; do
  say "MuJoCo: $m"
  if ! "$OUT/mujoco_bench" "$OUT/mj/$m.urdf" "$OUT/mj/$m.spec" auto "$MJ_REPEATS" "$MJ_SECONDS" \
      | tee "$OUT/mujoco_$m.txt"; then
    CHECK=1
  fi
  say "Pinocchio: $m"
  if ! "$OUT/pinocchio_bench" "$OUT/mj/$m.urdf" "$OUT/mj/$m.spec" auto "$MJ_REPEATS" "$MJ_SECONDS" \
      | tee "$OUT/pinocchio_$m.txt"; then
    CHECK=1
  fi
done

# 5. kinetostat's criterion benches. Estimates older than this run are not used.
SINCE=$(date +%s)
sleep 1
if [ "$QUICK" = 1 ]; then
  # Only what the table needs; the benches' own measurement times stay as set in the code.
  BENCHES=(
    "seed_step seed_step/with_reactions"
    "ur5_step ur5_step/with_reactions"
    "rnea rnea/"
    "chains chains_"
  )
  CRIT_ARGS=(--warm-up-time 1 --noplot)
else
  BENCHES=("seed_step" "ur5_step" "rnea" "chains")
  CRIT_ARGS=(--noplot)
fi
for b in "${BENCHES[@]}"; do
  set -- $b
  say "kinetostat: cargo bench --bench $1 -- ${2:-}"
  cargo bench --bench "$1" -- ${2:+"$2"} "${CRIT_ARGS[@]}" 2>&1 | tee "$OUT/cargo_bench_$1.txt"
done

# 6. The table.
say "table"
NOTE="Machine: $(nproc) cores, load average $(cut -d' ' -f1-3 /proc/loadavg) at the end of the run"
[ "$QUICK" = 1 ] && NOTE="$NOTE; QUICK=1 (short MuJoCo runs: a check, not a measurement)"
"$PYTHON" benches/peers/table.py --mujoco "$OUT" --criterion "$TARGET/criterion" \
  --since "$SINCE" --out "$OUT/table.md" --note "$NOTE."
if [ "$CHECK" != 0 ]; then
  echo "run.sh: MuJoCo's or Pinocchio's model differed from the URDF for at least one model (see above)" >&2
  exit 2
fi
