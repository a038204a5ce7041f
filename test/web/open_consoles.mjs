// Keeps N consoles open in Debian's chromium headless (playwright-core) for scripts/console_benchmark: prints
// "ready" once every page plots both yokes, then on SIGTERM / SIGINT prints one JSON line with what each page
// received per wall second over the time it was open after "ready" (messages per topic), its plot update rate
// (animation frames that drew new data, per wall second) and the milliseconds one such frame took, and exits.
//   node open_consoles.mjs --url http://127.0.0.1:PORT/ --pages 3 [--chromium /usr/bin/chromium]
import { createRequire } from "node:module";

const require = createRequire(new URL("../../web/package.json", import.meta.url));
const { chromium } = require("playwright-core");
const args = Object.fromEntries(
  process.argv.slice(2).reduce((acc, a, i, all) => (a.startsWith("--") ? [...acc, [a.slice(2), all[i + 1]]] : acc), []));
const n = Number(args.pages ?? 1);

const browser = await chromium.launch({
  executablePath: args.chromium ?? "/usr/bin/chromium",
  args: ["--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage"],
  // SIGTERM is this script's cue to report: playwright must not close the browser on it first.
  handleSIGINT: false, handleSIGTERM: false, handleSIGHUP: false,
});
const pages = [];
// What each page received per topic, and its plot updates (frames that drew new data) and their drawing time.
const counts = () => Promise.all(pages.map((p) => p.evaluate(() => (window.ayConsole ? {
  ...window.ayConsole.received, frames: window.ayConsole.frames, drawMs: window.ayConsole.drawMs,
} : { frames: 0, drawMs: 0 })).catch(() => ({ frames: 0, drawMs: 0 }))));
let ending = false;


for (let i = 0; i < n; i++) {
  const context = await browser.newContext({ viewport: { width: 1300, height: 1500 } });
  const page = await context.newPage();
  // The bridge may still be starting (the benchmark starts this with the launch): retry for a minute.
  for (let tries = 0; ; tries++) {
    try {
      await page.goto(args.url);
      break;
    } catch (e) {
      if (tries > 120) throw e;
      await new Promise((r) => setTimeout(r, 500));
    }
  }
  pages.push(page);
}
// SIGTERM before "ready": the report covers the time since the pages loaded, and says they were not ready.
let start = null;
const loaded = { t: Date.now(), counts: null };
process.on("SIGTERM", () => end());
process.on("SIGINT", () => end());
for (const page of pages) {
  await page.waitForFunction(() => {
    const r = window.ayConsole?.received ?? {};
    return (r["/pilot/hw/state"] ?? 0) > 10 && (r["/copilot/hw/state"] ?? 0) > 10;
  }, null, { timeout: 120000, polling: 200 });
}
start = { t: Date.now(), counts: await counts() };
console.log("ready");

async function end() {
  if (ending) return;
  ending = true;
  const ready = start !== null;
  if (!ready) start = { t: loaded.t, counts: pages.map(() => ({ frames: 0, drawMs: 0 })) };
  const now = await counts();
  const wall = (Date.now() - start.t) / 1000;
  const rates = now.map((c, i) => Object.fromEntries(Object.entries(c).filter(([k]) => k.startsWith("/")).map(([topic, k]) =>
    [topic, Math.round((10 * (k - (start.counts[i][topic] ?? 0))) / wall) / 10])));
  const frames = now.map((c, i) => Math.round((10 * (c.frames - start.counts[i].frames)) / wall) / 10);
  const drawMs = now.map((c, i) => Math.round((100 * (c.drawMs - start.counts[i].drawMs)) /
    Math.max(1, c.frames - start.counts[i].frames)) / 100);
  console.log(JSON.stringify({ pages: n, ready, window_s: Math.round(wall * 10) / 10, received_per_s: rates,
    plot_updates_per_s: frames, draw_ms_per_update: drawMs }));
  await browser.close();
  process.exit(0);
}
setInterval(() => {}, 1000);
