// Keeps N consoles open in Debian's chromium headless (playwright-core) for scripts/console_benchmark: prints
// "ready" once every page plots both yokes, then on SIGTERM / SIGINT (or after --duration seconds) prints one JSON
// line with, per page, over the time after "ready": what it received per wall second (messages per topic), its plot
// update rate (ticks of its redraw timer that drew new data, per wall second), its timer's ticks per second, and the
// milliseconds one update took (uPlot's canvas drawing included), and exits.
//   node open_consoles.mjs --url http://127.0.0.1:PORT/ --pages 3 [--chromium /usr/bin/chromium] [--duration S]
//        [--probe] [--empty-page] [--browser-per-page] [--chromium-args "--flag1 --flag2"]
// --probe injects page_probe.js into every page (a 20 ms timer of its own, animation frames, long tasks, WebSocket
// message events; independent of the console's code) and reports it; --empty-page opens one more page, an empty
// one with the probe, in the same browser at the same time (what the browser gives a page that does nothing);
// --browser-per-page starts a browser per page instead of a browser context per page.
import { createRequire } from "node:module";
import { readFileSync, readdirSync, writeFileSync } from "node:fs";

const require = createRequire(new URL("../../web/package.json", import.meta.url));
const { chromium } = require("playwright-core");
const flags = new Set(["probe", "empty-page", "browser-per-page"]);
// Linux schedules a session's processes as one group (CFS autogroup, /proc/sys/kernel/sched_autogroup_enabled):
// playwright starts chromium in a session of its own, so every process of a browser (its pages' renderers, GPU,
// network) shares one group's CPU against each other session's group, however many pages it shows.
// --autogroup-nice N sets that group's nice (-20..19; below 0 needs root): what the browser of an operator's desk
// machine, not one session among a loaded build machine's, would get. The report gives each browser's group.
const args = {};
for (let i = 2; i < process.argv.length; i++) {
  const a = process.argv[i];
  if (!a.startsWith("--")) continue;
  if (flags.has(a.slice(2))) args[a.slice(2)] = true;
  else args[a.slice(2)] = process.argv[++i];
}
const n = Number(args.pages ?? 1);
const probe = args.probe ? readFileSync(new URL("./page_probe.js", import.meta.url), "utf8") : null;

const childPids = () => readdirSync(`/proc/${process.pid}/task`).flatMap((t) => {
  try {
    return readFileSync(`/proc/${process.pid}/task/${t}/children`, "utf8").trim().split(/\s+/).filter(Boolean).map(Number);
  } catch (e) {
    return [];
  }
});
const autogroups = [];
async function launch() {
  const before = new Set(childPids());
  const b = await launchBrowser();
  const pid = childPids().find((p) => !before.has(p));
  let group = "unknown";
  try {
    if (pid && args["autogroup-nice"] !== undefined) writeFileSync(`/proc/${pid}/autogroup`, String(Number(args["autogroup-nice"])));
    if (pid) group = readFileSync(`/proc/${pid}/autogroup`, "utf8").trim();
  } catch (e) {
    group = `${group} (${e.message})`;
  }
  autogroups.push(group);
  return b;
}
const launchBrowser = () => chromium.launch({
  executablePath: args.chromium ?? "/usr/bin/chromium",
  args: ["--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage", ...(args["chromium-args"] ?? "").split(" ").filter(Boolean)],
  // SIGTERM is this script's cue to report: playwright must not close the browser on it first.
  handleSIGINT: false, handleSIGTERM: false, handleSIGHUP: false,
});
const browsers = [];
const bundles = (args.bundles ?? "").split(",").filter(Boolean).map((f) => readFileSync(f, "utf8"));
const pages = [];
let empty = null;
async function newPage() {
  if (args["browser-per-page"] || !browsers.length) browsers.push(await launch());
  const context = await browsers.at(-1).newContext({ viewport: { width: 1300, height: 1500 } });
  if (probe) await context.addInitScript(probe);
  const page = await context.newPage();
  // --bundles a.js,b.js: page i is served bundles[i % count] instead of the bridge's dist/console.js (an A/B of two
  // versions of the page in one run, on the same machine at the same time).
  const bundle = bundles.length ? bundles[pages.length % bundles.length] : null;
  if (bundle) await page.route("**/dist/console.js", (route) => route.fulfill({ body: bundle, contentType: "text/javascript" }));
  return page;
}
// What each page received per topic, its plot updates (timer ticks that drew new data), its timer's ticks and the
// time its updates took; with --probe, what the probe saw.
const counts = () => Promise.all(pages.map((p) => p.evaluate(() => (window.ayConsole ? {
  ...window.ayConsole.received, frames: window.ayConsole.frames, ticks: window.ayConsole.ticks ?? 0,
  drawMs: window.ayConsole.drawMs, presented: window.ayConsole.presented ?? 0,
} : { frames: 0, ticks: 0, drawMs: 0 })).catch(() => ({ frames: 0, ticks: 0, drawMs: 0 }))));
// --probe: the renderer's own accounting of each page's main thread (CDP Performance.getMetrics: seconds spent in
// tasks, in script, in style recalculation and layout; their counts), per wall second of the window.
const cdp = new Map();
const METRICS = ["TaskDuration", "ScriptDuration", "RecalcStyleDuration", "LayoutDuration", "RecalcStyleCount", "LayoutCount"];
async function metrics() {
  return Promise.all([...pages, ...(empty ? [empty] : [])].map(async (p) => {
    if (!cdp.has(p)) {
      const s = await p.context().newCDPSession(p);
      await s.send("Performance.enable");
      cdp.set(p, s);
    }
    const { metrics: m } = await cdp.get(p).send("Performance.getMetrics");
    return Object.fromEntries(m.filter((x) => METRICS.includes(x.name)).map((x) => [x.name, x.value]));
  }));
}
// --probe: each browser's processes' CPU time (CDP SystemInfo.getProcessInfo), summed per process type (browser,
// renderer, GPU, utility): with --browser-per-page, what each page costs in CPU rather than in wall time.
async function processCpu() {
  return Promise.all(browsers.map(async (b) => {
    if (!cdp.has(b)) cdp.set(b, await b.newBrowserCDPSession());
    const { processInfo } = await cdp.get(b).send("SystemInfo.getProcessInfo");
    const sums = {};
    for (const p of processInfo) sums[p.type] = (sums[p.type] ?? 0) + p.cpuTime;
    return sums;
  }));
}
const probes = (what) => Promise.all([...pages, ...(empty ? [empty] : [])].map((p) =>
  p.evaluate((w) => window.__probe?.[w]?.() ?? null, what).catch((e) => ({ error: String(e) }))));
let ending = false;

for (let i = 0; i < n; i++) {
  const page = await newPage();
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
if (args["empty-page"]) {
  empty = await newPage();
  await empty.goto("data:text/html,<!doctype html><title>empty</title><p>an empty page</p>");
  if (probe && !(await empty.evaluate(() => !!window.__probe))) await empty.evaluate(probe);
}
// SIGTERM before "ready": the report covers the time since the pages loaded, and says they were not ready.
let start = null;
const loaded = { t: Date.now() };
process.on("SIGTERM", () => end());
process.on("SIGINT", () => end());
for (const page of pages) {
  await page.waitForFunction(() => {
    const r = window.ayConsole?.received ?? {};
    return (r["/pilot/hw/state"] ?? 0) > 10 && (r["/copilot/hw/state"] ?? 0) > 10;
  }, null, { timeout: 120000, polling: 200 });
}
if (probe) await probes("reset");
start = { t: Date.now(), counts: await counts(), metrics: probe ? await metrics() : null, cpu: await processCpu() };
// --cpu-profile: the first page's main thread sampled over the window (CDP Profiler); the report lists the functions
// with the most self time (unminified names need an unminified bundle: AY_WEB_MINIFY=0 node web/build.mjs).
// --trace: chromium's own timeline (CDP Tracing, devtools.timeline) over the window: per thread of every renderer,
// the time inside the outermost events of each name (RunTask's children: the work the main thread did, by kind).
if (args.trace) {
  const b = await browsers[0].newBrowserCDPSession();
  const events = [];
  b.on("Tracing.dataCollected", ({ value }) => events.push(...value));
  cdp.set("trace", { b, events, done: new Promise((r) => b.once("Tracing.tracingComplete", r)) });
  await b.send("Tracing.start", { categories: "devtools.timeline,disabled-by-default-devtools.timeline,v8,blink,cc,gpu,viz", transferMode: "ReportEvents" });
}
if (args["cpu-profile"]) {
  const s = await pages[0].context().newCDPSession(pages[0]);
  await s.send("Profiler.enable");
  await s.send("Profiler.setSamplingInterval", { interval: 200 });
  await s.send("Profiler.start");
  cdp.set("profiler", s);
}
console.log("ready");
if (args.duration) setTimeout(end, 1000 * Number(args.duration));

async function end() {
  if (ending) return;
  ending = true;
  const ready = start !== null;
  if (!ready) start = { t: loaded.t, counts: pages.map(() => ({ frames: 0, ticks: 0, drawMs: 0 })) };
  const now = await counts();
  const probed = probe ? await probes("report") : null;
  const wall = (Date.now() - start.t) / 1000;
  let cpu = null;
  if (start.cpu) {
    cpu = (await processCpu()).map((c, i) => Object.fromEntries(Object.entries(c).map(([k, v]) =>
      [k, Math.round((1000 * (v - (start.cpu[i][k] ?? 0))) / wall) / 10])));
  }
  if (probed && start.metrics) {
    const m = await metrics();
    m.forEach((x, i) => {
      probed[i].main_thread = Object.fromEntries(METRICS.map((k) => [k.endsWith("Count") ? `${k}_per_s` : `${k}_ms_per_s`,
        Math.round((10 * (x[k] - start.metrics[i][k]) * (k.endsWith("Count") ? 1 : 1000)) / wall) / 10]));
    });
  }
  const perS = (k, i, key) => Math.round((10 * (k - (start.counts[i][key] ?? 0))) / wall) / 10;
  const rates = now.map((c, i) => Object.fromEntries(Object.entries(c).filter(([k]) => k.startsWith("/")).map(([topic, k]) =>
    [topic, perS(k, i, topic)])));
  const frames = now.map((c, i) => perS(c.frames, i, "frames"));
  const ticks = now.map((c, i) => perS(c.ticks, i, "ticks"));
  const presented = now.map((c, i) => perS(c.presented ?? 0, i, "presented"));
  const drawMs = now.map((c, i) => Math.round((100 * (c.drawMs - start.counts[i].drawMs)) /
    Math.max(1, c.frames - start.counts[i].frames)) / 100);
  let trace = null;
  if (cdp.has("trace")) {
    const t = cdp.get("trace");
    await t.b.send("Tracing.end");
    await t.done;
    const names = new Map();
    for (const e of t.events) if (e.ph === "M" && e.name === "thread_name") names.set(`${e.pid}:${e.tid}`, e.args.name);
    // Per thread: complete events sorted by start; an event counts where no event of the same thread encloses it,
    // other than RunTask / ThreadControllerImpl::RunTask (the scheduler's wrappers), so each ms is counted once.
    const byThread = new Map();
    for (const e of t.events) {
      if (e.ph !== "X" || !e.dur) continue;
      const k = `${e.pid}:${e.tid}`;
      if (!byThread.has(k)) byThread.set(k, []);
      byThread.get(k).push(e);
    }
    const wrappers = new Set(["RunTask", "ThreadControllerImpl::RunTask", "ThreadPool_RunTask", "SequenceManager RunTask"]);
    trace = {};
    for (const [k, evs] of byThread) {
      const tn = names.get(k) ?? k;
      evs.sort((a, b) => a.ts - b.ts || b.dur - a.dur);
      let end = -1;
      const sums = new Map();
      let busy = 0;
      let busyEnd = -1;
      for (const e of evs) {
        if (wrappers.has(e.name)) {
          if (e.ts >= busyEnd) { busy += e.dur; busyEnd = e.ts + e.dur; }
          continue;
        }
        if (e.ts < end) continue;
        end = e.ts + e.dur;
        sums.set(e.name, (sums.get(e.name) ?? 0) + e.dur);
      }
      const top = [...sums].sort((a, b) => b[1] - a[1]).slice(0, 12).map(([n, us]) => [n, Math.round(us / 100 / wall) / 10]);
      // and every event's own duration by name, nested ones too (what the outermost ones are made of)
      const all = new Map();
      for (const e of evs) if (!wrappers.has(e.name)) all.set(e.name, (all.get(e.name) ?? 0) + e.dur);
      const inclusive = [...all].sort((a, b) => b[1] - a[1]).slice(0, 30).map(([n, us]) => [n, Math.round(us / 100 / wall) / 10]);
      if (busy / 1000 / wall > 5 || (top[0] && top[0][1] > 5)) {
        trace[`${tn} ${k}`] = { tasks_ms_per_s: Math.round(busy / 1000 / wall), top, ...(tn === "CrRendererMain" ? { inclusive } : {}) };
      }
    }
  }
  let profile = null;
  if (cdp.has("profiler")) {
    const { profile: pr } = await cdp.get("profiler").send("Profiler.stop");
    const self = new Map();
    const dt = new Map();
    pr.samples.forEach((id, i) => dt.set(id, (dt.get(id) ?? 0) + (pr.timeDeltas[i + 1] ?? 0)));
    let total = 0;
    for (const node of pr.nodes) {
      const f = node.callFrame;
      const key = `${f.functionName || "(anonymous)"} ${f.url.split("/").pop()}:${f.lineNumber + 1}`;
      const us = dt.get(node.id) ?? 0;
      total += us;
      self.set(key, (self.get(key) ?? 0) + us);
    }
    profile = { sampled_ms_per_s: Math.round(total / 1000 / wall), top_self_ms_per_s: [...self].sort((a, b) => b[1] - a[1]).slice(0, 30)
      .map(([k, us]) => [k, Math.round(us / 100 / wall) / 10]) };
  }
  console.log(JSON.stringify({ pages: n, ...(profile ? { profile } : {}), ...(trace ? { trace } : {}), ready, window_s: Math.round(wall * 10) / 10, received_per_s: rates,
    plot_updates_per_s: frames, presented_per_s: presented, timer_ticks_per_s: ticks, draw_ms_per_update: drawMs,
    ...(probed ? { probe: probed.slice(0, n), ...(empty ? { empty_page_probe: probed[n] } : {}) } : {}),
    browsers: browsers.length, autogroups, ...(cpu ? { browser_cpu_percent_by_process_type: cpu } : {}) }));
  await Promise.all(browsers.map((b) => b.close()));
  process.exit(0);
}
setInterval(() => {}, 1000);
