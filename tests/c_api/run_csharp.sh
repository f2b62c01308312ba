#!/usr/bin/env bash
# run_csharp.sh SOURCE_DIR LIB_DIR REFERENCE CLIP WORK: compiles Consumer.cs
# with Debian's mcs, samples CLIP through libwavanim_c.so from C# (P/Invoke)
# and compares every joint position with the C++ runtime's (REFERENCE).
set -euo pipefail
source=$1 lib=$2 reference=$3 clip=$4 work=$5
mkdir -p "$work"
mcs -nologo -out:"$work/Consumer.exe" "$source/tests/c_api/Consumer.cs"
LD_LIBRARY_PATH="$lib${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}" mono "$work/Consumer.exe" "$clip" >"$work/csharp.txt"
"$reference" "$clip" >"$work/cpp.txt"
lines=$(wc -l <"$work/cpp.txt")
[ "$lines" -gt 100 ] || { echo "the reference printed $lines lines" >&2; exit 1; }
[ "$(wc -l <"$work/csharp.txt")" = "$lines" ] || { echo "C# printed $(wc -l <"$work/csharp.txt") lines, C++ $lines" >&2; exit 1; }
paste -d' ' "$work/csharp.txt" "$work/cpp.txt" | awk '
  { for (i = 1; i <= 5; ++i) if (i <= 2 ? $i != $(i + 5) : ($i - $(i + 5)) ^ 2 > 1e-12) { print "line " NR ": " $0; bad = 1; exit } }
  END { if (bad) exit 1; print NR " joint positions agree (C# through libwavanim_c.so against C++)" }'
