#!/bin/sh
# Exit 0 when this compiler can build and link a 32-bit x86 program (gcc-multilib).
tmp=$(mktemp -d) || exit 1
trap 'rm -rf "$tmp"' EXIT
printf 'int main(void){return 0;}\n' > "$tmp/t.c"
${CC:-cc} -m32 -o "$tmp/t" "$tmp/t.c" >/dev/null 2>&1 && "$tmp/t"
