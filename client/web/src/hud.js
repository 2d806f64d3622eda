// The HUD (chunks, triangles, MB received, last region latency, frames per second) and
// the banner (server unreachable, incompatible, an error, a chunk that failed its
// check). The banner text is also status.banner, for the tests.
export class Hud {
  constructor(status) {
    this.status = status;
    this.panel = document.getElementById("hud");
    this.banner = document.getElementById("banner");
    this.sticky = null;     // a problem shown until the page is reloaded
    this.transient = null;  // {text, until}
    this.connection = null; // text while not connected
  }

  // `text` null: connected.
  setConnection(text) { this.connection = text; this.#showBanner(); }

  problem(text, sticky) {
    if (sticky) this.sticky = this.sticky ?? text;
    else this.transient = { text, until: performance.now() + 8000 };
    this.#showBanner();
  }

  update() {
    const s = this.status;
    const mb = (s.bytesReceived / 1e6).toFixed(1);
    const packed = s.chunksMeshopt ? ` (meshopt, ${(s.canonicalBytes / Math.max(1, s.meshBytes)).toFixed(1)}x)` : "";
    const latency = s.lastRegionLatencyMs === null ? "-" : `${s.lastRegionLatencyMs} ms`;
    this.panel.textContent =
      `chunks ${s.chunksHeld} held · ${s.chunksReceived} received · ${s.chunksHashChecked} hash-checked · ${s.chunksWelded} welded\n` +
      `triangles ${(s.triangles / 1000).toFixed(0)}k · received ${mb} MB${packed} · last region ${latency} · ${s.fps.toFixed(0)} fps · ${s.mode}\n` +
      `WASD move · drag to look (double-click locks) · Q/E down/up · Shift run · O orbit`;
    if (this.transient && performance.now() > this.transient.until) { this.transient = null; this.#showBanner(); }
  }

  #showBanner() {
    const lines = [this.connection, this.sticky, this.transient?.text].filter(Boolean);
    this.status.banner = lines.length ? lines.join("\n") : null;
    this.banner.textContent = this.status.banner ?? "";
    this.banner.hidden = !lines.length;
    this.banner.className = this.sticky || this.transient ? "error" : "warning";
  }
}
