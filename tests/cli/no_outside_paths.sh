#!/bin/sh
# Shipped texts name no path outside the repository: README.md, docs/*.md,
# scripts/, examples/, the sources of the command and the library, and the
# --help of setloc and of every subcommand. A user of a clone or an install
# has nothing beside the repository, so "../x" leading out of it, an absolute
# /work/ path or the external spec's shared/spec are errors.
# Usage: no_outside_paths.sh SETLOC_BINARY SOURCE_DIR
set -u
bin=$1
# Run as plain "setloc", as a user would: the usage line shows the name it was called by.
PATH=$(cd "$(dirname "$bin")" && pwd -P):$PATH
export PATH
[ "$(basename "$bin")" = setloc ] || { echo "expected the binary named setloc, got $bin"; exit 1; }
root=$(cd "$2" && pwd -P)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
: >"$tmp/failures"

# check NAME FILE [DIR]: DIR is where relative paths of FILE start from;
# without it every "../" leads outside (help text has no place).
check() {
  grep -n -o -E '/work/[^ )`"]*|shared/spec[^ )`"]*' "$2" | while IFS= read -r hit; do
    echo "$1:$hit" >>"$tmp/failures"
  done
  grep -n -o -E '(\.\./)+[^ )`"'"'"']*' "$2" | while IFS= read -r hit; do
    path=${hit#*:}
    if [ $# -lt 3 ]; then
      echo "$1:$hit" >>"$tmp/failures"
      continue
    fi
    resolved=$(realpath -m "$3/$path")
    case $resolved in
      "$root" | "$root"/*) ;;
      *) echo "$1:$hit" >>"$tmp/failures" ;;
    esac
  done
}

for f in "$root"/README.md "$root"/docs/*.md; do
  check "${f#"$root"/}" "$f" "$(dirname "$f")"
done
for f in $(find "$root/scripts" "$root/examples" "$root/tools" "$root/src" "$root/include" "$root/interval" \
  "$root/sivia" -type f \( -name '*.md' -o -name '*.sh' -o -name '*.cpp' -o -name '*.hpp' \
  -o -name '*.json' -o -name '*.txt' \) | sort); do
  check "${f#"$root"/}" "$f" "$(dirname "$f")"
done

setloc --help >"$tmp/help" 2>&1 || echo "setloc --help: exit $?" >>"$tmp/failures"
check "setloc --help" "$tmp/help"
subcommands=$(sed -n '/^Subcommands:/,$p' "$tmp/help" | sed -n 's/^  \([a-z0-9][a-z0-9-]*\) .*/\1/p')
[ -n "$subcommands" ] || echo "setloc --help: no subcommands listed" >>"$tmp/failures"
for s in $subcommands; do
  setloc "$s" --help >"$tmp/help-$s" 2>&1 || echo "setloc $s --help: exit $?" >>"$tmp/failures"
  check "setloc $s --help" "$tmp/help-$s"
done

if [ -s "$tmp/failures" ]; then
  echo "Paths outside the repository in shipped texts (point to docs/cli.md instead):"
  cat "$tmp/failures"
  exit 1
fi
echo "no path outside the repository in README.md, docs/, sources and the help of: setloc" $subcommands
