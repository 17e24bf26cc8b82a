#!/usr/bin/env bash
# Checks that every relative link in README.md and docs/**/*.md resolves to a file or directory
# (bash, awk and grep only). Links in fenced code blocks and inline code are ignored, as are
# absolute URLs (scheme:...) and links to an anchor of the same page (#...); an anchor after a
# path is dropped before the path is checked.
#
#   scripts/check-doc-links.sh [FILE.md ...]
#
# A link to a file that a command generates (GENERATED below) is reported as a warning while the
# file does not exist yet. Exit status: 0 when every link resolves, 1 otherwise.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
cd "$root"

# Generated pages: path -> the command that writes it.
declare -A GENERATED=(
  [docs/parameters.md]="swarmplan params --markdown > docs/parameters.md"
  [docs/results.md]="make results"
)

files=("$@")
if [ ${#files[@]} -eq 0 ]; then
  files=(README.md)
  while IFS= read -r f; do files+=("$f"); done < <(find docs -name '*.md' | sort)
fi

# normalize PATH: resolve "." and ".." components without touching the file system.
normalize() {
  printf '%s\n' "$1" | awk -F/ '{
    n = 0
    for (i = 1; i <= NF; i++) {
      if ($i == "" || $i == ".") continue
      if ($i == "..") { if (n > 0 && part[n] != "..") n--; else part[++n] = ".."; continue }
      part[++n] = $i
    }
    s = ""; for (i = 1; i <= n; i++) s = s (i > 1 ? "/" : "") part[i]; print s
  }'
}

bad=0
checked=0
for f in "${files[@]}"; do
  dir="$(dirname "$f")"
  # FILE:LINE<TAB>target for every [text](target) outside code.
  while IFS=$'\t' read -r line target; do
    case "$target" in
      ''|'#'*|*://*|mailto:*) continue ;;
    esac
    path="${target%%#*}"
    path="${path%% *}"            # drop a title: (file.md "title")
    [ -n "$path" ] || continue
    if [ "${path:0:1}" = "/" ]; then resolved="$(normalize "${path:1}")"; else resolved="$(normalize "$dir/$path")"; fi
    checked=$((checked + 1))
    if [ -e "$resolved" ]; then continue; fi
    if [ -n "${GENERATED[$resolved]+x}" ]; then
      echo "$f:$line: warning: $target -> $resolved is generated and does not exist yet (${GENERATED[$resolved]})"
      continue
    fi
    echo "$f:$line: broken link: $target -> $resolved"
    bad=$((bad + 1))
  done < <(awk '
    /^[[:space:]]*(```|~~~)/ { fence = !fence; next }
    fence { next }
    {
      s = $0
      gsub(/`[^`]*`/, "", s)                       # inline code
      while (match(s, /\]\([^)]*\)/)) {
        t = substr(s, RSTART + 2, RLENGTH - 3)
        print NR "\t" t
        s = substr(s, RSTART + RLENGTH)
      }
    }' "$f")
done
echo "check-doc-links: ${#files[@]} files, $checked relative links, $bad broken"
[ "$bad" -eq 0 ]
