# `binsynth report`: the HTML page of a binsynth dataset and of a bare BOP dataset (no
# scene_gt_info, depth or binsynth records), rendered in headless Chromium; the screenshot is
# not blank and the page holds one tile per sampled view; a folder that is no dataset is one
# error line and no report.
source "$(dirname "$0")/common.sh"
cat > "$T/ds.yaml" <<YAML
seed: 4
scenes: 3
views: 2
part: {mesh: $SRC/scenes/models/channel.ply, units: mm}
count: 12
bin: {inner_size: [120, 100, 50], wall: 5}
camera: {resolution: [200, 150], intrinsics: {fx: 190, fy: 190, cx: 99.5, cy: 74.5}}
render: {spp: 2, max_bounces: 1}
YAML
"$BINSYNTH" generate "$T/ds.yaml" --out "$T/ds" --cache "$T/cache" 2>/dev/null
"$BINSYNTH" report "$T/ds" --out "$T/rep" --views 4 2>"$T/log" || fail "report failed: $(cat "$T/log")"
# A bare BOP dataset: the same without binsynth's records, scene_gt_info and depth.
cp -r "$T/ds" "$T/bare"
rm -rf "$T/bare/binsynth_dataset.json" "$T/bare"/train_pbr/*/scene_gt_info.json "$T/bare"/train_pbr/*/depth "$T/bare"/train_pbr/*/scene_physics.json
"$BINSYNTH" report "$T/bare" --out "$T/rep_bare" --views 10 --validate 0 2>"$T/log" || fail "report on a bare dataset failed: $(cat "$T/log")"
"$PY" - "$T" <<'PYEOF'
import sys, os, re
T = sys.argv[1]
for rep, tiles, plots in (("rep", 4, {"instances_per_image.svg", "per_object.svg", "visib_fract.svg", "depth.svg", "cameras.svg"}),
                          ("rep_bare", 6, {"instances_per_image.svg", "per_object.svg", "cameras.svg"})):
    html = open(f"{T}/{rep}/index.html").read()
    assert html.count('class="tile"') == tiles, (rep, html.count('class="tile"'))
    assert set(os.listdir(f"{T}/{rep}/plots")) == plots, (rep, os.listdir(f"{T}/{rep}/plots"))
    for src in re.findall(r'src="([^"]+)"', html):
        assert os.path.isfile(f"{T}/{rep}/{src}"), (rep, src)
    assert html.count('class="id"') > 10, "no instance id labels"
    for svg in plots:
        s = open(f"{T}/{rep}/plots/{svg}").read()
        assert s.startswith("<svg") and s.rstrip().endswith("</svg>")
    if rep == "rep":
        assert "valid:" in html and "binsynth_dataset.json" in html
    else:
        assert "skipped" in html and "no binsynth_dataset.json" in html
PYEOF
# Not a dataset: one line, exit 2, no report.
expect_error 2 "not a BOP dataset root" -- "$BINSYNTH" report "$T" --out "$T/rep_bad"
[ ! -e "$T/rep_bad" ] || fail "a report was written for a folder that is no dataset"
# Headless Chromium renders the page; the screenshot is not blank.
browser=$(command -v chromium || command -v chromium-browser || true)
if [ -z "$browser" ]; then
  echo "report: SKIPPED the browser check (no chromium; scripts/setup --tests installs it)"
  exit 77
fi
for rep in rep rep_bare; do
  timeout 120 "$browser" --headless --no-sandbox --disable-gpu --hide-scrollbars --window-size=1200,1600 \
    --screenshot="$T/$rep.png" "file://$T/$rep/index.html" >/dev/null 2>&1 || fail "chromium could not render $rep"
  "$PY" - "$T/$rep.png" <<'PYEOF'
import sys, png, numpy as np
r = png.Reader(filename=sys.argv[1]); w, h, rows, info = r.asRGBA8()
a = np.array(list(rows), dtype=np.uint8).reshape(h, w, 4)[:, :, :3].astype(int)
nonwhite = (a.min(axis=-1) < 235).mean()
colours = len(np.unique(a.reshape(-1, 3) // 8, axis=0))
assert nonwhite > 0.08, f"the screenshot is almost blank ({nonwhite:.3f} non-white)"
assert colours > 200, f"the screenshot has only {colours} colours: no images rendered"
print(sys.argv[1], "non-white %.2f, colours %d" % (nonwhite, colours))
PYEOF
done
echo "report: ok"
