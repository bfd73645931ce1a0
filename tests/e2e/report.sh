#!/usr/bin/env bash
# rotorhq report, seen as a person sees it (README "Design-review report"): the page is rendered by
# headless Chromium (Debian's chromium; .ci/test installs it and sets ROTORHQ_REQUIRE_CHROMIUM=1,
# elsewhere the Chromium checks are skipped when it is missing) and checked:
#  1. nothing is fetched from anywhere (no external script, style, image, frame, font, url());
#  2. no console message (a deliberate error in a copy shows that the check sees them);
#  3. every chart's SVG is rendered with its point inside its plot area (a layout probe script
#     added to a copy measures the rendered boxes);
#  4. the numbers carried in data- attributes equal those of `eval --json` for the same session,
#     at the default session and after an optimization (whose trail is drawn point by point);
#  5. print to PDF: a sensible page count (a page per section and a few more);
#  6. a screenshot of each section (not blank);
#  7. the page's structure equals the golden file at the default session (tests/e2e/golden; times,
#     version and numbers are not part of it). ROTORHQ_UPDATE_GOLDEN=1 rewrites it.
#  8. bad input: one sentence, exit 2, no file touched.
# ROTORHQ_REPORT_SCREENSHOTS=DIR keeps the screenshots (the README's picture comes from this run).
# Usage: report.sh PATH-TO-ROTORHQ REPO-ROOT
set -u
exe=$1
repo=$2
source "$repo/tests/e2e/lib/checks.bash"
check="$repo/tests/e2e/lib/report_check.py"
golden="$repo/tests/e2e/golden/report_structure.txt"
cd "$TMP" || exit 1
export HOME="$TMP"
sections=(overview design charts constraints history time-histories modes studies provenance)

ok "session new" "$exe" session new --session s.json
ok "report of the default session" "$exe" report --session s.json -o s.html
"$exe" eval --json --session s.json >s-eval.json 2>/dev/null
python3 "$check" static s.html || fail "the page refers outside itself"

# 7. The structure at the default session.
python3 "$check" skeleton s.html >skeleton.txt
if [ "${ROTORHQ_UPDATE_GOLDEN:-0}" = 1 ]; then
  mkdir -p "$(dirname "$golden")" && cp skeleton.txt "$golden"
  echo "report: golden structure rewritten ($golden)"
fi
diff -u "$golden" skeleton.txt >skeleton.diff ||
  fail "the page's structure differs from $golden (ROTORHQ_UPDATE_GOLDEN=1 rewrites it): $(head -40 skeleton.diff)"

# An optimized session with a study: history, trail, time histories, a study map.
cp s.json o.json
ok "optimize 3 iterations" "$exe" optimize --session o.json --max-iter 3
ok "grid study" "$exe" study --session o.json --name map --kind grid --vary k_beta=50000:110000:3 \
  --vary k_zeta=100000:200000:3 -o map.csv --quiet
ok "report of the optimized session" "$exe" report --session o.json -o o.html
"$exe" eval --json --session o.json >o-eval.json 2>/dev/null
python3 "$check" static o.html || fail "the optimized session's page refers outside itself"
grep -q 'data-study="map"' o.html || fail "the study is not in the report"
grep -q 'id="history-objective"' o.html || fail "the optimization history plot is missing"
# The trail: the accepted iterations before the current design (the last one is the design).
accepted=$(python3 -c "
import json; s = json.load(open('o.json'))
h = [r for r in s['history'] if r.get('accepted', True) and r.get('constraints')]
d = s['design']
print(sum(1 for r in h if r['design'] != d))")

# A design the model cannot trim: the report is written, says so, and shows no number as a value.
python3 -c "
import json; s = json.load(open('s.json'))
s['aircraft']['fuselage']['gross_mass_kg'] = 60000.0
json.dump(s, open('f.json', 'w'), indent=1)"
"$exe" report --session f.json -o f.html >/dev/null 2>f.err
rc=$?
[ "$rc" = 3 ] || fail "the report of a design that cannot be trimmed exits $rc, not 3: $(cat f.err)"
grep -q "could not be evaluated" f.err || fail "the failed evaluation is not said on stderr: $(cat f.err)"
grep -q 'id="failure"' f.html || fail "the failed evaluation's page does not say so"
"$exe" eval --json --session f.json >f-eval.json 2>/dev/null
python3 "$check" numbers f.html f-eval.json || fail "the failed evaluation's page shows numbers as values"

# 8. Bad input.
echo "not a report" >notes.html
usage_error "missing session" "does not exist" "$exe" report --session nothere.json -o x.html
[ -e nothere.json ] && fail "a report of a missing session created it"
usage_error "existing file" "not a rotorhq report" "$exe" report --session s.json -o notes.html
[ "$(cat notes.html)" = "not a report" ] || fail "a refused report touched the existing file"
sum_before=$(sha256sum s.json)
usage_error "the session itself" "session file itself" "$exe" report --session s.json -o s.json
[ "$(sha256sum s.json)" = "$sum_before" ] || fail "a refused report changed the session file"
mkfifo pipe.html
usage_error "a FIFO" "not a regular file" timeout 10 "$exe" report --session s.json -o pipe.html
usage_error "a folder" "is a folder" "$exe" report --session s.json -o "$TMP"
ok "again over its own report" "$exe" report --session s.json -o s.html
ok "--force over another file" "$exe" report --session s.json -o notes.html --force
grep -q 'name="generator" content="rotorhq' notes.html || fail "--force did not write the report"

browser=$(command -v chromium || command -v chromium-browser || true)
if [ -z "$browser" ]; then
  if [ "${ROTORHQ_REQUIRE_CHROMIUM:-0}" = 1 ]; then
    fail "chromium is not installed (apt-get install chromium)"
  else
    echo "report: Chromium checks SKIPPED, chromium is not installed"
  fi
  [ "$FAILS" = 0 ] || { echo "report: $FAILS check(s) failed"; exit 1; }
  exit 0
fi
headless() {  # headless ARGS... URL: one Chromium run with its own profile, stderr to chromium.log
  timeout -k 10 120 "$browser" --headless --no-sandbox --disable-gpu --hide-scrollbars --no-first-run --disable-dev-shm-usage \
    --user-data-dir="$(mktemp -d "$TMP/profile.XXXXXX")" --enable-logging=stderr --v=0 "$@" 2>>chromium.log
}
probe='<script>(function(){var c=[],s=[];document.querySelectorAll("svg.hq-chart").forEach(function(v){
var a=v.querySelector(".plot-area").getBoundingClientRect(),p=v.querySelector(".hq-point"),r=null;
if(p){var b=p.getBoundingClientRect();r={cx:b.x+b.width/2,cy:b.y+b.height/2,w:b.width};}
var g=v.getBoundingClientRect();c.push({id:v.dataset.chartId,area:{x:a.x,y:a.y,w:a.width,h:a.height},
point:r,svg:{w:g.width,h:g.height}});});document.querySelectorAll("svg").forEach(function(v){
var b=v.getBoundingClientRect();s.push([v.id,b.width,b.height]);});
document.body.setAttribute("data-probe",JSON.stringify({charts:c,svgs:s}));})();</script>'

for name in s o; do
  # 2. The page as it is: its DOM, and no console message.
  : >chromium.log
  headless --dump-dom "file://$TMP/$name.html" >"$name-dom.html"
  [ -s "$name-dom.html" ] || fail "Chromium dumped no DOM of $name.html: $(tail -3 chromium.log)"
  if grep -q 'CONSOLE' chromium.log; then fail "console messages on $name.html: $(grep CONSOLE chromium.log | head -3)"; fi
  # 4. Its numbers.
  python3 "$check" numbers "$name-dom.html" "$name-eval.json" || fail "$name.html's numbers differ from eval --json"
  # 3. The rendered layout, measured by a probe in a copy.
  sed "s#</body>#${probe//$'\n'/}</body>#" "$name.html" >"$name-probe.html"
  headless --window-size=1280,1000 --dump-dom "file://$TMP/$name-probe.html" >"$name-probe-dom.html"
  python3 "$check" probe "$name-probe-dom.html" "$name-eval.json" || fail "$name.html's charts are not rendered as they should be"
done
python3 "$check" trail o-dom.html "$accepted" || fail "the trail does not show every accepted iteration"

# 2'. The console check sees a page's errors (a copy with a deliberate one).
sed 's#</body>#<script>console.error("deliberate"); undefined_function();</script></body>#' s.html >bad.html
: >chromium.log
headless --dump-dom "file://$TMP/bad.html" >/dev/null
grep -q 'CONSOLE.*deliberate' chromium.log || fail "the console check does not see console errors: $(tail -3 chromium.log)"

# 5. Print to PDF: a page break before each of the 9 sections, and long sections over more pages.
headless --no-pdf-header-footer --print-to-pdf="$TMP/o.pdf" "file://$TMP/o.html" >/dev/null
[ -s o.pdf ] || fail "Chromium printed no PDF: $(tail -3 chromium.log)"
[ -s o.pdf ] && { python3 "$check" pdf o.pdf 9 40 || fail "the PDF's page count is not sensible"; }

# 6. A screenshot of each section (the others hidden in a copy).
shots=${ROTORHQ_REPORT_SCREENSHOTS:-$TMP/shots}
mkdir -p "$shots"
for s in "${sections[@]}"; do
  sed "s#</head>#<style>section:not(\#$s){display:none}</style></head>#" o.html >"shot-$s.html"
  headless --window-size=1200,1900 --screenshot="$shots/report-$s.png" "file://$TMP/shot-$s.html" >/dev/null
  python3 "$check" png "$shots/report-$s.png" 1200 || fail "the screenshot of section $s"
done

[ "$FAILS" = 0 ] || { echo "report: $FAILS check(s) failed"; exit 1; }
echo "report: all checks passed"
