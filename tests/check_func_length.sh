#!/usr/bin/env bash
# tests/check_func_length.sh BUILD - the house's function lengths (issue 22):
# no function in src/ (or the library's headers) longer than 80 lines, none
# in tools/ longer than 100,
# counted from the first line of the signature to the closing brace by
# tests/func_lengths.py (which skips braces in comments and strings). The
# measure itself is checked on a scratch file, so a counter that finds
# nothing cannot pass.
set -u
cd "$(dirname "$0")/.."
. tests/checklib.sh
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

{ echo 'static int zk__f(int a,'; echo '                 int b)'; echo '{'
  echo '    const char *s = "}{"; /* } */'
  for i in $(seq 1 5); do echo "    a += b; // {"; done
  echo '    return a;'; echo '}'
  echo 'static const int zk__t[] = {1, 2};'
  echo 'struct zk__s { int x; };'
  echo 'static inline __attribute__((always_inline)) int zk__g(void) { return 1; }'
  echo 'static double (*zk__h(int n))[3]'; echo '{'; echo '    return 0;'; echo '}'
  echo '#define ZK__M(x) \'; echo '    static int zk__m_##x(void) { \'; echo '        return 0; \'; echo '    }'; } > "$tmp/f.c"
got=$(python3 tests/func_lengths.py "$tmp/f.c" | awk '{print $1, $3}' | tr '\n' ' ')
[ "$got" = "11 zk__f 4 zk__h 1 zk__g " ] && ok "func_lengths counts a function from its signature to its brace" ||
    no "func_lengths on a known file: '$got', want '11 zk__f 4 zk__h 1 zk__g '"

long=$(python3 tests/func_lengths.py --over 80 src/*.c src/*.h include/zednik/*.h)
[ -z "$long" ] && ok "no function in src/ is longer than 80 lines" ||
    no "functions in src/ longer than 80 lines: $(echo "$long" | tr '\n' ';')"
long=$(python3 tests/func_lengths.py --over 100 $(git ls-files 'tools/*.[ch]' 2>/dev/null || find tools -name '*.[ch]'))
[ -z "$long" ] && ok "no function in tools/ is longer than 100 lines" ||
    no "functions in tools/ longer than 100 lines: $(echo "$long" | tr '\n' ';')"
[ "$fails" -eq 0 ]
