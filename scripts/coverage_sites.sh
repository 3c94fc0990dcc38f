#!/usr/bin/env bash
# The many-beacon coverage run: 10^4 seeded three-stop sites in four kinds of 2 500
# (scripts/seeded_sites.py), located with `setloc locate --jsonl --compact --all-stops
# --threads 1` and checked against their truth by scripts/check_sites.py. Results are recorded
# in docs/reliability.md.
#
#   scripts/coverage_sites.sh [OUTDIR] [KIND...]     (kinds a b c d; default all)
#
# Kind b's results take about 13 GB (some sites have thousands of genuine hypotheses when only
# three directions are sure); OUTDIR defaults to ./coverage-sites. Exit 1 when a kind fails.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
setloc=${SETLOC:-$root/build/tools/setloc}
out=${1:-coverage-sites}
shift || true
kinds=("$@")
[ ${#kinds[@]} -gt 0 ] || kinds=(a b c d)
mkdir -p "$out"
cd "$out"
args_of() {
  case $1 in
    a) echo --seed 101 --beacons 8 --measurements 5 --spurious 1 --near-pass-share 0.1 --errors bound ;;
    b) echo --seed 202 --beacons-min 3 --beacons-max 20 --measurements auto --spurious 1 \
            --near-pass-share 0.2 --errors bound ;;
    c) echo --seed 303 --beacons-min 8 --beacons-max 20 --measurements 8 --spurious 2 \
            --near-pass-share 0.1 --errors uniform ;;
    d) echo --seed 404 --beacons-min 3 --beacons-max 12 --measurements auto --spurious 0 \
            --near-pass-share 0.2 --errors bound ;;
    *) echo "coverage_sites.sh: unknown kind '$1' (a, b, c or d)" >&2; exit 2 ;;
  esac
}
status=0
for kind in "${kinds[@]}"; do
  # shellcheck disable=SC2046
  python3 "$root/scripts/seeded_sites.py" --count 2500 --stops 3 --untracked-share 0.5 \
    $(args_of "$kind") --truth "$kind.truth" > "$kind.jsonl"
  # Exit 3 (some scene incomplete) is a result, not a failure: the checker reads it.
  /usr/bin/time -f "%e s, peak %M KB" "$setloc" locate --jsonl --compact --all-stops --threads 1 \
    < "$kind.jsonl" > "$kind.out" 2> "$kind.err" || [ $? -eq 3 ]
  echo "== kind $kind: $(tail -1 "$kind.err"), $(grep -c incomplete "$kind.err" || true) incomplete"
  python3 "$root/scripts/check_sites.py" "$kind.jsonl" "$kind.truth" "$kind.out" | tail -7 ||
    status=1
done
exit $status
