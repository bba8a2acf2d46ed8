"""The live view's single HTML page: polls /status.json and reloads the pictures on a new cycle.

Plain HTML and a few lines of JavaScript, nothing fetched from elsewhere.  The token, if the
page was opened with ``?token=...``, is passed on to every request it makes.
"""
from __future__ import annotations

PAGE = """<!doctype html>
<html lang="en"><head><meta charset="utf-8"><title>pta-robot live view</title>
<style>
 body { font-family: sans-serif; margin: 12px; background: #fafafa; color: #222; }
 h1 { font-size: 18px; margin: 0 0 8px 0; }
 #bar span { display: inline-block; margin-right: 18px; }
 #state, #label { font-weight: bold; }
 .row { display: flex; flex-wrap: wrap; gap: 12px; align-items: flex-start; margin-top: 10px; }
 figure { margin: 0; } figcaption { font-size: 12px; color: #555; }
 #panorama { width: 100%; max-width: 1571px; }
 #blob { width: 394px; image-rendering: pixelated; border: 1px solid #999; }
 #raw { width: 360px; } #birdseye { width: 360px; }
 pre { font-size: 11px; background: #eee; padding: 6px; margin: 0; max-width: 520px; overflow: auto; }
 #estop { display: none; background: #c00; color: white; font-weight: bold; padding: 6px 14px; }
</style></head>
<body>
<h1>pta-robot live view</h1>
<div id="bar"><span>state <span id="state">-</span></span><span>cycle <span id="cycle">0</span></span>
<span>affordance <span id="label">-</span></span><span>trials <span id="trials">0</span></span>
<span>FM <span id="fm">0</span></span><span>link <span id="link">-</span></span>
<span>battery <span id="battery">-</span></span><span id="age"></span>
<button id="estop">E-STOP</button></div>
<div class="row">
 <figure><img id="raw" alt="raw frame"><figcaption>raw frame</figcaption></figure>
 <figure><img id="birdseye" alt="bird's-eye"><figcaption>imagined runs from above (last: thick)</figcaption></figure>
 <figure><img id="blob" alt="blob image"><figcaption>blob image (IM input)</figcaption><pre id="timings"></pre></figure>
</div>
<div class="row"><figure style="width:100%"><img id="panorama" alt="panorama">
<figcaption>panorama with segments</figcaption></figure></div>
<script>
const token = new URLSearchParams(location.search).get("token");
const q = (extra) => { const p = new URLSearchParams(extra); if (token) p.set("token", token); return "?" + p; };
const names = {raw: "raw.jpg", birdseye: "birdseye.png", blob: "blob.png", panorama: "panorama.jpg"};
let shown = -1;
function set(id, v) { document.getElementById(id).textContent = (v === null || v === undefined) ? "-" : v; }
async function poll() {
  try {
    const r = await fetch("status.json" + q({}), {cache: "no-store"});
    const s = await r.json();
    set("state", s.state); set("cycle", s.cycle); set("label", s.label); set("trials", s.trials);
    set("fm", s.fm_invocations);
    set("link", s.link && ("up" in s.link) ? (s.link.up ? "up" : "DOWN") : "-");
    set("battery", s.battery_v === null || s.battery_v === undefined ? null : s.battery_v.toFixed(1) + " V");
    document.getElementById("timings").textContent = JSON.stringify(s.timings_ms || {}, null, 1);
    document.getElementById("estop").style.display = s.server && s.server.estop && token ? "inline" : "none";
    if (s.cycle !== shown && s.cycle > 0) {
      shown = s.cycle;
      for (const [id, file] of Object.entries(names)) {
        const img = document.getElementById(id);
        if (s.server && s.server.pictures.includes(file)) img.src = "img/" + file + q({cycle: s.cycle});
      }
    }
  } catch (e) { set("age", "no answer: " + e); }
  setTimeout(poll, POLL_MS);
}
document.getElementById("estop").onclick = () => fetch("estop" + q({}), {method: "POST"});
poll();
</script></body></html>
"""


def page(poll_ms: int) -> bytes:
    """The page, polling every ``poll_ms`` ms."""
    return PAGE.replace("POLL_MS", str(int(poll_ms))).encode("utf-8")
