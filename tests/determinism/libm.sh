#!/usr/bin/env bash
# hapsim's libm does not depend on the CPU: libm_probe prints one hash under glibc hwcaps masks
# that select glibc's SSE2, FMA and AVX2 code paths, and Bullet's libm calls bind to hapsim's
# functions, not glibc's (docs/determinism.md). Usage: libm.sh LIBM_PROBE HAPSIM
set -euo pipefail
probe=$1 hapsim=$2
want=$("$probe")
status=0
for mask in -FMA -AVX2 -AVX,-AVX2,-FMA,-FMA4; do
  got=$(GLIBC_TUNABLES=glibc.cpu.hwcaps=$mask "$probe")
  if [[ $got == "$want" ]]; then echo "ok   hwcaps=$mask: $got"; else
    echo "FAIL hwcaps=$mask: '$got', unmasked '$want'"
    status=1
  fi
done
# the dynamic linker's bindings: Bullet's sinf and atan2f come from the hapsim executable
bindings=$(LD_DEBUG=bindings "$hapsim" --version 2>&1 >/dev/null)
for sym in sinf cosf atan2f sincosf; do
  if grep -q "libBulletDynamics.*to $hapsim .*\`$sym'\|libBulletCollision.*to $hapsim .*\`$sym'" <<<"$bindings"; then
    echo "ok   Bullet's $sym binds to hapsim"
  else
    echo "FAIL Bullet's $sym does not bind to hapsim:"
    grep "\`$sym'" <<<"$bindings" | grep -i bullet | head -3
    status=1
  fi
done
exit $status
