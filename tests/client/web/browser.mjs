// Headless Debian Chromium (/usr/bin/chromium) driven by puppeteer-core (no browser
// download), with WebGL on SwiftShader: software rendering, so frame rates measured
// here are a lower bound of any machine with a GPU.
import { createRequire } from "node:module";
import { mkdtempSync, rmSync } from "node:fs";
import { tmpdir } from "node:os";
import { join } from "node:path";

// Packages are installed in client/web/node_modules (npm ci): resolve from there.
const requireWeb = createRequire(new URL("../../../client/web/package.json", import.meta.url));
export const importWeb = async (name) => import(requireWeb.resolve(name));

export async function launchBrowser() {
  const puppeteer = (await importWeb("puppeteer-core")).default;
  const profile = mkdtempSync(join(tmpdir(), "cave-viewer-chromium-"));
  const browser = await puppeteer.launch({
    executablePath: process.env.CHROMIUM_BIN || "/usr/bin/chromium",
    headless: true,
    userDataDir: profile,
    args: [
      "--no-sandbox",  // tests run as root in CI
      "--use-angle=swiftshader", "--enable-unsafe-swiftshader", "--ignore-gpu-blocklist",
      // The machine has no network beyond loopback: no background connections.
      "--disable-background-networking", "--disable-component-update", "--disable-sync",
      "--disable-quic", "--no-first-run", "--disable-default-apps",
    ],
  });
  const close = async () => { await browser.close(); rmSync(profile, { recursive: true, force: true }); };
  return { browser, close };
}

// Opens `url` in a page of width x height; console errors are collected in page.errors.
export async function openPage(browser, url, width = 960, height = 600) {
  const page = await browser.newPage();
  page.errors = [];
  page.on("console", (m) => { if (m.type() === "error") page.errors.push(m.text()); });
  page.on("pageerror", (e) => page.errors.push(String(e)));
  await page.setViewport({ width, height });
  await page.goto(url, { waitUntil: "load" });
  return page;
}

// Polls window.caveStatus until `predicate(status)` (a function source evaluated in the
// page) holds; rejects with the last status after `timeoutMs`.
export async function waitForStatus(page, predicate, timeoutMs, what) {
  try {
    await page.waitForFunction(`(${predicate})(window.caveStatus ?? {})`, { timeout: timeoutMs, polling: 100 });
  } catch (e) {
    const s = await page.evaluate(() => JSON.stringify(window.caveStatus));
    throw new Error(`${what}: not reached in ${timeoutMs} ms; status ${s}; page errors ${JSON.stringify(page.errors)}`);
  }
  return page.evaluate(() => window.caveStatus);
}

// Measures a PNG screenshot in a blank page of the browser: the share of pixels that
// differ from `clear` ([r, g, b]) by more than 6 per channel, and the number of
// distinct shades (colours quantised to 16 levels a channel) covering at least 0.1 %
// of the picture each.
export async function measurePicture(browser, png, clear) {
  const page = await browser.newPage();
  try {
    return await page.evaluate(async (src, clearRgb) => {
      const img = new Image();
      img.src = src;
      await img.decode();
      const c = document.createElement("canvas");
      c.width = img.width;
      c.height = img.height;
      const g = c.getContext("2d");
      g.drawImage(img, 0, 0);
      const d = g.getImageData(0, 0, c.width, c.height).data;
      let differing = 0;
      const shades = new Map();
      for (let i = 0; i < d.length; i += 4) {
        if (Math.abs(d[i] - clearRgb[0]) > 6 || Math.abs(d[i + 1] - clearRgb[1]) > 6 ||
            Math.abs(d[i + 2] - clearRgb[2]) > 6) ++differing;
        const q = ((d[i] >> 4) << 8) | ((d[i + 1] >> 4) << 4) | (d[i + 2] >> 4);
        shades.set(q, (shades.get(q) ?? 0) + 1);
      }
      const pixels = d.length / 4;
      const distinct = [...shades.values()].filter((n) => n >= pixels / 1000).length;
      return { width: c.width, height: c.height, differingShare: differing / pixels, shades: distinct };
    }, `data:image/png;base64,${Buffer.from(png).toString("base64")}`, clear);
  } finally {
    await page.close();
  }
}
