// The console in a real browser (issue 21): Debian's chromium headless driven by playwright-core (the system
// browser, no download), against the bridge of a running sim.launch (test/web/console_browser.test starts it and
// reads the effects back over ROS in console_browser.py). Each step is a check written to --results as JSON:
// [{name, ok, detail}], in order; a failed step ends the run (the later ones depend on it).
//   node console_browser.mjs --url http://127.0.0.1:PORT/ --open-url http://127.0.0.1:PORT2/ \
//        --results out.json [--screenshot console.png] [--chromium /usr/bin/chromium]
import { createRequire } from "node:module";
import { existsSync, writeFileSync } from "node:fs";

const require = createRequire(new URL("../../web/package.json", import.meta.url));
const { chromium } = require("playwright-core");

const args = Object.fromEntries(
  process.argv.slice(2).reduce((acc, a, i, all) => (a.startsWith("--") ? [...acc, [a.slice(2), all[i + 1]]] : acc), []));
const STEP_TIMEOUT_MS = Number(args["step-timeout"] ?? 60000); // a bound on a wait, never a margin the test needs
const MIN_UPDATES_PER_S = 10; // the plot rate a loaded CI machine keeps (docs/performance.md: 45 per second on a desk share)
const RATE_WINDOW_S = 5; // [s wall] the shortest window it is measured over
const checks = [];
const save = () => writeFileSync(args.results, JSON.stringify(checks, null, 1));

async function step(name, fn) {
  const started = Date.now();
  try {
    const detail = await fn();
    checks.push({ name, ok: true, detail: String(detail ?? ""), seconds: (Date.now() - started) / 1000 });
  } catch (e) {
    checks.push({ name, ok: false, detail: String(e?.stack ?? e), seconds: (Date.now() - started) / 1000 });
    save();
    throw e;
  }
  save();
}

const text = (page, selector) => page.locator(selector).first().textContent();
const waitText = (page, selector, predicate, what) =>
  page.waitForFunction(
    ([sel, src]) => {
      const e = document.querySelector(sel);
      // eslint-disable-next-line no-new-func
      return e && new Function("t", `return (${src})(t)`)(e.textContent);
    },
    [selector, predicate.toString()],
    { timeout: STEP_TIMEOUT_MS, polling: 100 },
  ).catch(async (e) => {
    throw new Error(`${what}: ${selector} shows "${await text(page, selector).catch(() => "?")}" (${e.message.split("\n")[0]})`);
  });

async function confirm(page, action) {
  await confirmClick(page, `[data-action="${action}"]`);
}

async function confirmClick(page, selector) {
  await page.locator(selector).click();
  await page.locator("#confirm[open]").waitFor({ timeout: STEP_TIMEOUT_MS });
  await page.locator("#confirm-ok").click();
}

async function setParam(page, name, value) {
  await page.locator(`[data-param="${name}"]`).fill(String(value));
  await page.locator(`[data-set="${name}"]`).click();
}

const browser = await chromium.launch({
  executablePath: args.chromium ?? "/usr/bin/chromium",
  args: ["--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage"],
});
let failed = false;
try {
  const page = await browser.newPage({ viewport: { width: 1300, height: 1500 } });
  const pageErrors = [];
  page.on("pageerror", (e) => pageErrors.push(e.message));
  await page.goto(args.url);

  await step("plots receive data from both yokes", async () => {
    // Both yokes' plots hold points of their own topics, and the window scrolls (the newest time advances).
    const plotted = () => page.evaluate(() => [...window.ayConsole.yokes.values()].map((y) => ({
      name: y.name,
      position: y.position.plot.data[0].length, torque: y.torque.plot.data[0].length,
      current: y.current.plot.data[0].length, t: y.torque.plot.data[0].at(-1) ?? -1,
      finite: y.position.plot.data[2].every(Number.isFinite) && y.torque.plot.data[1].every(Number.isFinite),
    })));
    await page.waitForFunction(() => {
      const ys = [...window.ayConsole.yokes.values()];
      return ys.length === 2 && ys.every((y) => y.position.plot.data[0].length > 20 &&
        y.torque.plot.data[0].length > 20 && y.current.plot.data[0].length > 20);
    }, null, { timeout: STEP_TIMEOUT_MS, polling: 100 });
    const first = await plotted();
    await page.waitForFunction((t0) => [...window.ayConsole.yokes.values()].every((y, i) =>
      (y.torque.plot.data[0].at(-1) ?? -1) > t0[i]), first.map((y) => y.t), { timeout: STEP_TIMEOUT_MS, polling: 100 });
    const names = first.map((y) => y.name).join(", ");
    if (names !== "pilot, copilot") throw new Error(`yokes on the page: ${names}`);
    if (!first.every((y) => y.finite)) throw new Error(`non-finite points plotted: ${JSON.stringify(first)}`);
    if (pageErrors.length) throw new Error(`page errors: ${pageErrors.join("; ")}`);
    return JSON.stringify(await plotted());
  });

  // The plot rate, over the wall time of the steps below up to the Ja steps (no wait of its own unless they took
  // less than RATE_WINDOW_S): animation frames that showed a redraw with new data (ayConsole.presented).
  const rateFrom = { t: Date.now(), ...(await page.evaluate(() => ({
    presented: window.ayConsole.presented, received: window.ayConsole.received["/pilot/hw/state"] ?? 0,
    sim: window.ayConsole.time })))};

  await step("the injected fault shows the trip cause and its time", async () => {
    await waitText(page, '[data-field="/pilot/trip"]', (t) => t.includes("peak current"), "trip cause");
    await waitText(page, '[data-field="/pilot/monitor"]', (t) => t === "TRIPPED", "monitor state");
    await waitText(page, '[data-field="/pilot/drive"]', (t) => t === "DISABLED", "drive state");
    const trip = await text(page, '[data-field="/pilot/trip"]');
    const m = /at t = ([0-9.]+) s \(cycle (\d+)\)/.exec(trip);
    if (!m) throw new Error(`no trip time in "${trip}"`);
    // faults: current_spike 1.0 s (1000 cycles) after the hardware's first cycle; the peak tolerance is 0.02 s
    if (!(Number(m[2]) >= 1000 && Number(m[2]) <= 1040)) throw new Error(`trip at cycle ${m[2]}, the spike starts at cycle 1000`);
    return trip;
  });

  await step("a cancelled confirmation does nothing", async () => {
    await page.locator('[data-action="/pilot/enable"]').click();
    await page.locator("#confirm[open]").waitFor({ timeout: STEP_TIMEOUT_MS });
    await page.locator("#confirm-cancel").click();
    const calls = await page.evaluate(() => window.ayConsole.log.filter((l) => l.includes("/pilot/hw/enable")).length);
    if (calls !== 0) throw new Error("the cancelled enable was sent");
    return "no call";
  });

  await step("reset and enable, each confirmed, bring the yoke back", async () => {
    await confirm(page, "/pilot/reset trip");
    await waitText(page, '[data-field="/pilot/action"]', (t) => t.startsWith("/pilot/safety/reset: done"), "reset");
    await waitText(page, '[data-field="/pilot/monitor"]', (t) => t === "ok", "monitor after the reset");
    await confirm(page, "/pilot/enable");
    await waitText(page, '[data-field="/pilot/action"]', (t) => t.startsWith("/pilot/hw/enable: done"), "enable");
    await waitText(page, '[data-field="/pilot/drive"]', (t) => t === "ENABLED", "drive after the enable");
    await waitText(page, '[data-field="/pilot/trip"]', (t) => t === "", "trip text after the reset");
    return await text(page, '[data-field="/pilot/action"]');
  });

  await step(`the page plots at least ${MIN_UPDATES_PER_S} updates per second`, async () => {
    // At least MIN_UPDATES_PER_S plot updates per wall second, or a quarter of the pilot's hw/state messages the page
    // received per wall second where the lockstep sim ran slower than that (the bridge decimates on the sim clock:
    // 40 messages per sim second). A page that keeps up shows one update per message or more (the two yokes' and
    // the two topics' messages come at different times); the console without its redraw fix drew 0.2 per second
    // on a loaded machine while it received 40 messages per second (docs/performance.md).
    const wait = RATE_WINDOW_S * 1000 - (Date.now() - rateFrom.t);
    if (wait > 0) await new Promise((r) => setTimeout(r, wait));
    const now = await page.evaluate(() => ({
      presented: window.ayConsole.presented, received: window.ayConsole.received["/pilot/hw/state"] ?? 0,
      sim: window.ayConsole.time, scheduler: window.ayConsole.drawScheduler }));
    const wall = (Date.now() - rateFrom.t) / 1000;
    const updates = (now.presented - rateFrom.presented) / wall;
    const received = (now.received - rateFrom.received) / wall;
    const needed = Math.min(MIN_UPDATES_PER_S, received / 4);
    const figures = `${updates.toFixed(1)} plot updates per second over ${wall.toFixed(1)} s, ` +
      `${received.toFixed(1)} /pilot/hw/state messages received per second, ` +
      `the sim at ${((now.sim - rateFrom.sim) / wall).toFixed(2)} x real time, redraws by ${now.scheduler}`;
    if (!(received > 0)) throw new Error(`no /pilot/hw/state message in the window: ${figures}`);
    if (!(updates >= needed)) throw new Error(`${figures}: fewer than ${needed.toFixed(1)}`);
    return figures;
  });

  await step("Ja 0.5 is requested and then in force after the smoothing", async () => {
    await setParam(page, "/pilot/controller/Ja", 0.5);
    await waitText(page, '[data-requested="/pilot/controller/Ja"]', (t) => t === "0.5", "requested Ja");
    await waitText(page, '[data-inforce="/pilot/controller/Ja"]', (t) => t === "0.5000", "Ja in force");
    const refusal = await text(page, '[data-refusal="/pilot/controller/Ja"]');
    if (refusal) throw new Error(`a refusal is shown for an accepted value: ${refusal}`);
    return "in force 0.5000";
  });

  await step("an unsafe Ja shows the suite's refusal and leaves 0.5 in force", async () => {
    await setParam(page, "/pilot/controller/Ja", 0.01);
    await waitText(page, '[data-refusal="/pilot/controller/Ja"]', (t) => t.includes("/pilot/controller/Ja = 0.01 refused, 0.5 stays"), "refusal");
    const refusal = await text(page, '[data-refusal="/pilot/controller/Ja"]');
    // the controller's own reason follows the bridge's summary (read from /rosout)
    if (!/stays: .+/.test(refusal)) throw new Error(`no reason from the controller in "${refusal}"`);
    const t0 = await page.evaluate(() => window.ayConsole.time);
    await page.waitForFunction((t) => window.ayConsole.time > t + 0.5, t0, { timeout: STEP_TIMEOUT_MS });
    const inForce = await text(page, '[data-inforce="/pilot/controller/Ja"]');
    const requested = await text(page, '[data-requested="/pilot/controller/Ja"]');
    if (inForce !== "0.5000" || requested !== "0.5") throw new Error(`after the refusal: in force ${inForce}, requested ${requested}`);
    return refusal;
  });

  if (args.screenshot) {
    await step("screenshot", async () => {
      await page.screenshot({ path: args.screenshot, fullPage: true });
      return args.screenshot;
    });
  }

  await step("a recorded session starts and stops, each confirmed", async () => {
    await confirmClick(page, "#record-start");
    await waitText(page, "#recording-state", (t) => t.startsWith("recording: /"), "recording state");
    const bag = (await text(page, "#recording-state")).replace("recording: ", "");
    // rosbag opens <bag>.active with its first message: stopped before, it writes no bag (the machine is loaded).
    const until = Date.now() + STEP_TIMEOUT_MS;
    while (!existsSync(`${bag}.active`) && Date.now() < until) await new Promise((r) => setTimeout(r, 100));
    if (!existsSync(`${bag}.active`)) throw new Error(`rosbag did not open ${bag}.active`);
    const t0 = await page.evaluate(() => window.ayConsole.time);
    await page.waitForFunction((t) => window.ayConsole.time > t + 1.0, t0, { timeout: STEP_TIMEOUT_MS });
    await confirmClick(page, "#record-stop");
    await waitText(page, "#recording-state", (t) => t === "recording: off", "recording state after the stop");
    return bag;
  });
  await page.close();  // the read-only page below runs alone: the machine is shared

  await step("without the token, on a non-loopback bridge, a control is refused", async () => {
    const open = await browser.newPage({ viewport: { width: 1300, height: 900 } });
    const t0 = Date.now();
    const lap = (what) => console.log(`read-only page: ${what} after ${(Date.now() - t0) / 1000} s`);
    await open.goto(args["open-url"]);
    await waitText(open, "#access", (t) => t.startsWith("read-only"), "access badge");
    lap("read-only badge");
    await open.waitForFunction(() => window.ayConsole.parameters.has("/pilot/controller/Ja"), null, { timeout: STEP_TIMEOUT_MS });
    lap("parameters");
    await setParam(open, "/pilot/controller/Ja", 0.7);
    await waitText(open, '[data-refusal="/pilot/controller/Ja"]', (t) => t.includes("read-only client (no token)"), "refusal");
    lap("Ja refused");
    await confirm(open, "/pilot/disable");
    await waitText(open, '[data-field="/pilot/action"]', (t) => t.includes("read-only client (no token)"), "disable refused");
    const refusal = await text(open, '[data-refusal="/pilot/controller/Ja"]');
    await open.close();
    return refusal;
  });
} catch (e) {
  failed = true;
  console.error(e);
} finally {
  await browser.close();
  save();
}
process.exit(failed ? 1 : 0);
