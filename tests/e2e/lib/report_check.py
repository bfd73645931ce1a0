#!/usr/bin/env python3
"""Checks of a rotorhq HTML report as headless Chromium rendered it (tests/e2e/report.sh).

Sub-commands (each prints 'FAIL: ...' lines and exits 1 on a failure):
  static REPORT                     nothing is fetched: no external script, style, image, frame,
                                    font or url(); only JSON data blocks as scripts
  numbers DOM EVAL_JSON             the numbers carried in data- attributes of the DOM Chromium
                                    built equal those of `eval --json` (exactly, as doubles)
  probe DOM EVAL_JSON               the layout probe's result: every chart's SVG rendered, its point
                                    inside its plot area
  trail DOM COUNT                   every chart with a point shows COUNT trail points
  pdf PDF MIN MAX                   the PDF has MIN..MAX pages
  png PNG WIDTH                     a screenshot WIDTH pixels wide that is not blank
  skeleton REPORT                   prints the page's structure (the golden test compares it)
"""
import html.parser
import json
import re
import struct
import sys
import zlib

FAILS = []


def fail(msg):
    FAILS.append(msg)
    print("FAIL: " + msg)


class Tree(html.parser.HTMLParser):
    """Elements as (tag, attrs dict, depth, text) in document order."""

    VOID = {"meta", "link", "br", "img", "input", "hr", "col", "source", "wbr", "area", "base"}

    def __init__(self):
        super().__init__(convert_charrefs=True)
        self.elements, self.stack = [], []

    def handle_starttag(self, tag, attrs):
        el = {"tag": tag, "attrs": dict(attrs), "depth": len(self.stack), "text": "",
              "parents": [e["tag"] for e in self.stack]}
        self.elements.append(el)
        if tag not in self.VOID:
            self.stack.append(el)

    def handle_startendtag(self, tag, attrs):
        self.handle_starttag(tag, attrs)
        if tag not in self.VOID and self.stack and self.stack[-1]["tag"] == tag:
            self.stack.pop()

    def handle_endtag(self, tag):
        for i in range(len(self.stack) - 1, -1, -1):
            if self.stack[i]["tag"] == tag:
                del self.stack[i:]
                return

    def handle_data(self, data):
        if self.stack:
            self.stack[-1]["text"] += data


def parse(path):
    t = Tree()
    with open(path, encoding="utf-8") as f:
        t.feed(f.read())
    return t.elements


def static(report):
    text = open(report, encoding="utf-8").read()
    for el in parse(report):
        tag, a = el["tag"], el["attrs"]
        if tag in ("img", "iframe", "frame", "object", "embed", "link", "audio", "video", "source"):
            fail(f"a <{tag}> element: {a}")
        if tag == "script" and (a.get("type") != "application/json" or "src" in a):
            fail(f"a script that is not a JSON data block: {a}")
        for name in ("src", "href", "xlink:href", "srcset", "data", "poster", "action"):
            v = a.get(name)
            if v is not None and not v.startswith("#"):
                fail(f"<{tag} {name}=\"{v}\"> refers outside the page")
    for m in re.finditer(r"url\(\s*([^)]*)\)", text):
        if not m.group(1).strip("'\" ").startswith("#"):
            fail(f"a CSS url() outside the page: {m.group(0)}")
    if re.search(r"@import|@font-face", text):
        fail("the style imports or fetches fonts")


def close(a, b):
    return a == b


def num(v):
    return None if v in (None, "") else float(v)


def rows(els, key):
    """The attributes of the table rows that carry `key`, by its value."""
    return {el["attrs"][key]: el["attrs"] for el in els if el["tag"] == "tr" and key in el["attrs"]}


def numbers(dom, eval_json):
    ev = json.load(open(eval_json))
    els = parse(dom)
    checked = 0
    # Design rows.
    design = rows(els, "data-variable")
    if set(design) != set(ev["design"]):
        fail(f"design rows {sorted(design)} differ from eval's {sorted(ev['design'])}")
    for name, a in design.items():
        if num(a["data-value"]) != ev["design"].get(name):
            fail(f"design {name}: page {a['data-value']}, eval {ev['design'].get(name)}")
        checked += 1
    # Constraint rows.
    by_name = {c["name"]: c for c in ev.get("constraints", [])}
    constraints = rows(els, "data-constraint")
    if ev["status"] != "ok":
        # Nothing may read as a value: every constraint without one, no chart point, no summary
        # number.
        for name, a in constraints.items():
            if a.get("data-value"):
                fail(f"constraint {name} has the value {a['data-value']} although the evaluation failed")
        if any("hq-point" in el["attrs"].get("class", "").split() for el in els):
            fail("a chart shows a point although the evaluation failed")
        summ = [el["attrs"] for el in els if el["attrs"].get("id") == "summary"]
        for key in ("data-objective", "data-control-effort", "data-violation"):
            if summ and summ[0].get(key):
                fail(f"summary {key} = {summ[0][key]} although the evaluation failed")
        if not constraints:
            fail("the failed evaluation's page lists no constraints (as unknown)")
        print(f"numbers: the failed evaluation shows no value ({len(constraints)} constraints unknown)")
        return
    if set(constraints) != set(by_name):
        fail(f"constraint rows {sorted(constraints)} differ from eval's {sorted(by_name)}")
    for name, a in constraints.items():
        c = by_name.get(name)
        if c is None:
            continue
        page = num(a["data-value"])
        if page != c["value"]:
            fail(f"constraint {name}: page g {a['data-value']}, eval {c['value']}")
        lvl = a.get("data-level") or None
        if (int(lvl) if lvl else None) != c["level"]:
            fail(f"constraint {name}: page Level {lvl}, eval {c['level']}")
        if a.get("data-class") != c["class"]:
            fail(f"constraint {name}: page class {a.get('data-class')}, eval {c['class']}")
        checked += 1
    # Chart points.
    charts, current = {}, None
    for el in els:
        a = el["attrs"]
        if el["tag"] == "svg" and "data-chart-id" in a:
            current = a["data-chart-id"]
            charts[current] = None
        if "hq-point" in a.get("class", "").split() and current and "data-x" in a:
            charts[current] = a
    if set(charts) != set(ev.get("charts", {})):
        fail(f"charts {sorted(charts)} differ from eval's {sorted(ev.get('charts', {}))}")
    for cid, a in charts.items():
        e = ev["charts"].get(cid)
        if e is None:
            continue
        if a is None:
            if e["x"] is not None:
                fail(f"chart {cid}: no point on the page, eval has ({e['x']}, {e['y']})")
            continue
        for key, ekey in (("data-x", "x"), ("data-y", "y"), ("data-g", "g")):
            if num(a[key]) != e[ekey]:
                fail(f"chart {cid} {ekey}: page {a[key]}, eval {e[ekey]}")
        if int(a["data-level"]) != e["level"]:
            fail(f"chart {cid} Level: page {a['data-level']}, eval {e['level']}")
        checked += 1
    # The summary.
    summ = [el["attrs"] for el in els if el["attrs"].get("id") == "summary"]
    if len(summ) != 1:
        fail("no summary block")
    elif ev["status"] == "ok":
        s = summ[0]
        pairs = (("data-objective", ev["objective"]),
                 ("data-control-effort", ev["control_effort"]["total_deg2_s"]),
                 ("data-violation", ev["violation"]))
        for key, want in pairs:
            if num(s[key]) != want:
                fail(f"summary {key}: page {s[key]}, eval {want}")
        if (s["data-feasible"] == "true") != ev["feasible"]:
            fail(f"summary feasible: page {s['data-feasible']}, eval {ev['feasible']}")
        checked += 4
    # The embedded evaluation equals eval --json but for its timing.
    blocks = [el for el in els if el["attrs"].get("id") == "evaluation-json"]
    if len(blocks) != 1:
        fail("no embedded evaluation JSON")
    else:
        emb = json.loads(blocks[0]["text"])
        for d in (emb, ev):
            d.pop("seconds", None)
        if emb != ev:
            diff = [k for k in set(emb) | set(ev) if emb.get(k) != ev.get(k)]
            fail(f"the embedded evaluation differs from eval --json in {sorted(diff)}")
    print(f"numbers: {checked} values equal eval --json")


def probe(dom, eval_json):
    ev = json.load(open(eval_json))
    body = [el for el in parse(dom) if el["tag"] == "body"]
    if not body or "data-probe" not in body[0]["attrs"]:
        fail("the layout probe did not run (no data-probe on <body>)")
        return
    p = json.loads(body[0]["attrs"]["data-probe"])
    ids = {c["id"] for c in p["charts"]}
    if not ids:
        fail("no chart is rendered")
    if ev["status"] == "ok" and ids != set(ev.get("charts", {})):
        fail(f"rendered charts {sorted(ids)} differ from eval's {sorted(ev.get('charts', {}))}")
    for c in p["charts"]:
        area, pt = c["area"], c["point"]
        if c["svg"]["w"] < 200 or c["svg"]["h"] < 200:
            fail(f"chart {c['id']} is rendered {c['svg']['w']} x {c['svg']['h']} px")
        if area["w"] < 150 or area["h"] < 100:
            fail(f"chart {c['id']}: plot area {area['w']} x {area['h']} px")
        defined = (ev.get("charts", {}).get(c["id"]) or {}).get("x") is not None
        if defined and pt is None:
            fail(f"chart {c['id']}: eval has a point, the page draws none")
        if pt is not None:
            inside = (area["x"] <= pt["cx"] <= area["x"] + area["w"] and
                      area["y"] <= pt["cy"] <= area["y"] + area["h"])
            if not inside or pt["w"] <= 0:
                fail(f"chart {c['id']}: point at ({pt['cx']:.1f}, {pt['cy']:.1f}) px outside its "
                     f"plot area {area}")
    for sid, w, h in p["svgs"]:
        if w <= 0 or h <= 0:
            fail(f"svg {sid or '(no id)'} is not rendered ({w} x {h})")
    print(f"probe: {len(p['charts'])} charts rendered with their point inside the plot area, "
          f"{len(p['svgs'])} SVGs in all")


def trail(dom, count):
    count = int(count)
    current, n = None, {}
    for el in parse(dom):
        a = el["attrs"]
        if el["tag"] == "svg" and "data-chart-id" in a:
            current = a["data-chart-id"]
            n[current] = 0
        if "trail-point" in a.get("class", "").split() and current:
            n[current] += 1
    if count < 1 or not n:
        fail(f"nothing to check: {count} accepted entries, {len(n)} charts")
    for cid, k in n.items():
        if k != count:
            fail(f"chart {cid}: {k} trail points, expected {count}")
    print(f"trail: {count} points on each of {len(n)} charts")


def pdf(path, lo, hi):
    data = open(path, "rb").read()
    if not data.startswith(b"%PDF"):
        fail(f"{path} is not a PDF")
        return
    pages = len(re.findall(rb"/Type\s*/Page(?![a-zA-Z])", data))
    if not int(lo) <= pages <= int(hi):
        fail(f"the PDF has {pages} pages, expected {lo}..{hi}")
    print(f"pdf: {pages} pages")


def png(path, width):
    data = open(path, "rb").read()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        fail(f"{path} is not a PNG")
        return
    pos, idat, w = 8, b"", 0
    while pos < len(data):
        n, kind = struct.unpack(">I4s", data[pos:pos + 8])
        chunk = data[pos + 8:pos + 8 + n]
        if kind == b"IHDR":
            w, h, depth, color = struct.unpack(">IIBB", chunk[:10])
        elif kind == b"IDAT":
            idat += chunk
        pos += 12 + n
    if w != int(width):
        fail(f"{path}: {w} px wide, expected {width}")
    bpp = {2: 3, 6: 4}.get(color, 0)
    if depth != 8 or not bpp:
        fail(f"{path}: unexpected PNG format (depth {depth}, colour type {color})")
        return
    raw, stride = zlib.decompress(idat), w * bpp
    prev, ink, total = bytearray(stride), 0, 0
    for y in range(h):
        f, line = raw[y * (stride + 1)], bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for i in range(stride):
            a = line[i - bpp] if i >= bpp else 0
            b, c = prev[i], prev[i - bpp] if i >= bpp else 0
            if f == 1:
                line[i] = (line[i] + a) & 255
            elif f == 2:
                line[i] = (line[i] + b) & 255
            elif f == 3:
                line[i] = (line[i] + (a + b) // 2) & 255
            elif f == 4:
                pa, pb, pc = abs(b - c), abs(a - c), abs(a + b - 2 * c)
                pr = a if pa <= pb and pa <= pc else b if pb <= pc else c
                line[i] = (line[i] + pr) & 255
        if y % 4 == 0:
            for x in range(0, w, 4):
                total += 1
                ink += min(line[x * bpp:x * bpp + 3]) < 200
        prev = line
    if ink < 0.004 * total:
        fail(f"{path} is blank ({ink} of {total} sampled pixels are not white)")
    print(f"png: {path} {w} x {h}, {100.0 * ink / max(total, 1):.1f} % ink")


def skeleton(report):
    """The page's structure: elements with their id, class, identity attributes and the names of
    their data- attributes; headings' and column headers' text. Numbers, times and the version are
    not part of it. Inside SVG only the classed elements and <title>; repeated lines collapsed."""
    keep_text = {"h1", "h2", "h3", "caption", "th"}
    ident = ("data-chart-id", "data-constraint", "data-variable", "data-study", "data-level")
    lines = []
    for el in parse(report):
        tag, a, par = el["tag"], el["attrs"], el["parents"]
        in_svg = "svg" in par
        if in_svg and not a.get("class") and tag != "title":
            continue
        parts = [tag]
        if "id" in a:
            parts.append("#" + re.sub(r"\d+", "N", a["id"]) if in_svg else "#" + a["id"])
        if a.get("class"):
            parts.append("." + ".".join(a["class"].split()))
        for k in ident:
            if k in a and not (k == "data-level" and tag == "tr"):
                parts.append(f"[{k}={a[k]}]")
        names = sorted(k for k in a if k.startswith("data-") and k not in ident)
        if names:
            parts.append("{" + ",".join(names) + "}")
        if tag in keep_text and a.get("scope") != "row" and tag != "h1":
            text = " ".join(el["text"].split())
            if text and tag != "title":
                parts.append('"' + text + '"')
        if tag == "title" and not in_svg:
            parts = ["title"]
        lines.append("  " * el["depth"] + " ".join(parts))
    out, prev, n = [], None, 0
    for line in lines + [None]:
        if line == prev:
            n += 1
            continue
        if prev is not None:
            out.append(prev + (f"  x{n}" if n > 1 else ""))
        prev, n = line, 1
    print("\n".join(out))


def main():
    cmd, args = sys.argv[1], sys.argv[2:]
    {"static": static, "numbers": numbers, "probe": probe, "trail": trail, "pdf": pdf,
     "png": png, "skeleton": skeleton}[cmd](*args)
    sys.exit(1 if FAILS else 0)


if __name__ == "__main__":
    main()
