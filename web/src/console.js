// The operator console (docs/console.md): a thin client of the bridge's Foxglove WebSocket protocol.
// Everything it shows comes from the suite's topics, decoded against the definitions the bridge advertises; every
// control is a parameter set or a service call that the bridge passes to the suite's own checks, and the refusal
// text the suite answers is shown beside the input that asked. Nothing is computed here that the suite computes.
import { FoxgloveClient } from "@foxglove/ws-protocol";
import { parse as parseDefinition } from "@foxglove/rosmsg";
import { MessageReader, MessageWriter } from "@foxglove/rosmsg-serialization";
import uPlot from "uplot";
import yaml from "js-yaml";

const WINDOW_S = 10; // scrolling window of the plots [s] (the ROS clock: sim time in lockstep)
// The plotted topics at 40 per second (maxRateHz): 40 plot updates per second where the page keeps up, a third less
// of the page's work than the bridge's default 60 (docs/performance.md measures it on a loaded machine).
const PLOT_RATE_HZ = 40;
// The plots are redrawn every 20 ms when new data came: a page that keeps up draws one update per message of the
// plotted topics, PLOT_RATE_HZ. The redraw is a task of priority "user-blocking" (the Prioritized Task Scheduling
// API, scheduler.postTask; a setInterval where it is missing), run before the WebSocket messages that wait: a page
// short of CPU received and decoded every message but its 20 ms setInterval ran every 4-5 s behind them, 0.2 plot
// updates per second (docs/performance.md, "Why the pages plotted less than they received").
const DRAW_PERIOD_MS = 20;
// The text of the plotted topics (drive state, fault bits, cycle, clock, impedance in force) is refreshed at 5 Hz.
const TEXT_PERIOD_MS = 200;
const DRIVE_STATES = ["DISABLED", "ENABLED", "FAULT"];
const FAULT_BITS = [
  [1, "command timeout"], [2, "non-finite command"], [4, "unauthorized command"], [8, "torque clamped"],
  [16, "safety trip"], [32, "sensor"], [64, "drive fault"], [128, "verdict stale"],
];
const REASONS = ["none", "peak current", "I2t", "torque overload", "position limit", "velocity limit",
  "stale state", "deadline miss", "instability", "non-finite state", "drive fault", "sensor fault"];
const COUPLING_MODES = ["independent", "rigid", "spring", "priority"];
const IMPEDANCE = [["Ja", "kg·m²"], ["Da", "N·m·s/rad"], ["Ka", "N·m/rad"], ["smoothing_time", "s"]];
const COUPLING_GAINS = [["sync_stiffness", "N·m/rad"], ["sync_damping", "N·m·s/rad"], ["Kc", "N·m/rad"],
  ["Dc", "N·m·s/rad"], ["follow_stiffness", "N·m/rad"], ["follow_torque_max", "N·m"],
  ["dual_input_threshold", "N·m"]];

const $ = (id) => document.getElementById(id);
const el = (tag, attrs = {}, ...children) => {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) {
    if (k === "class") e.className = v;
    else if (k.startsWith("data-")) e.setAttribute(k, v);
    else e[k] = v;
  }
  for (const c of children) e.append(c);
  return e;
};
// Text set only when it changes: the state topics arrive at up to 60 Hz each.
const setText = (e, t) => {
  if (e && e.textContent !== t) e.textContent = t;
};
const setClass = (e, c) => {
  if (e.className !== c) e.className = c;
};
const fmt = (v, digits = 3) => (typeof v === "number" && Number.isFinite(v) ? v.toFixed(digits) : "–");
const seconds = (stamp) => stamp.sec + stamp.nsec * 1e-9;

// State shared with the tests (test/web/console_browser.mjs reads it; nothing in it is a control).
const ay = {
  connected: false, control: null, channels: new Map(), services: new Map(), yokes: new Map(),
  parameters: new Map(), refusals: new Map(), received: {}, log: [], recording: null, time: 0,
  // The plot update rate, for the benchmark and the tests: frames that drew new data, and the milliseconds the
  // page spent drawing them (performance.now() clock).
  frames: 0, drawMs: 0, ticks: 0, presented: 0, drawScheduler: null,
};
window.ayConsole = ay;

function logLine(text, level = "info") {
  ay.log.push(text);
  const li = el("li", { class: level }, `${new Date().toLocaleTimeString()}  ${text}`);
  $("log").prepend(li);
  while ($("log").children.length > 50) $("log").lastChild.remove();
}

// ------------------------------------------------------------------------------------------ connection

const params = new URLSearchParams(location.search);
const wsUrl = `${location.protocol === "https:" ? "wss" : "ws"}://${location.host}/${location.search}`;
const ws = new WebSocket(wsUrl, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]);
const client = new FoxgloveClient({ ws });
const readers = new Map(); // subscription id -> { topic, reader, onMessage }
let nextCallId = 1;
const pendingCalls = new Map(); // call id -> { service, reader, done }
let nextRequest = 1;
const pendingSets = new Map(); // request id -> { names, refused: Set }

client.on("open", () => {
  ay.connected = true;
  $("connection").textContent = "connected";
  $("connection").className = "badge ok";
});
client.on("close", () => {
  ay.connected = false;
  $("connection").textContent = "disconnected (reload to reconnect)";
  $("connection").className = "badge bad";
});
client.on("error", () => logLine("WebSocket error", "error"));
client.on("serverInfo", (info) => {
  ay.control = info.metadata?.control !== "false";
  $("access").textContent = ay.control ? "controls enabled" : "read-only (no token): controls are refused";
  $("access").className = ay.control ? "badge ok" : "badge warn";
  document.title = `${info.name} console`;
});
client.on("status", (s) => {
  const text = s.message;
  logLine(text, s.level >= 2 ? "error" : s.level === 1 ? "warn" : "info");
  // A refusal names the parameter ("/pilot/controller/Ja = 0.01 refused, 0.5 stays: ...", or "refused: set
  // /pilot/controller/Ja: read-only client (no token)"): show it beside that input.
  for (const name of ay.parameters.keys()) {
    if (text.includes(`${name} `) || text.includes(`${name}:`)) {
      ay.refusals.set(name, text);
      showRefusal(name, text);
      for (const p of pendingSets.values()) if (p.names.includes(name)) p.refused.add(name);
    }
  }
});
client.on("advertise", (channels) => {
  for (const c of channels) ay.channels.set(c.topic, c);
  layout();
});
client.on("advertiseServices", (services) => {
  for (const s of services) ay.services.set(s.name, s);
  layout();
});
client.on("message", ({ subscriptionId, data }) => {
  const r = readers.get(subscriptionId);
  if (!r) return;
  let msg;
  try {
    msg = r.reader.readMessage(data);
  } catch (e) {
    logLine(`${r.topic}: does not decode against its definition: ${e}`, "error");
    return;
  }
  ay.received[r.topic] = (ay.received[r.topic] ?? 0) + 1;
  r.onMessage(msg);
});
client.on("parameterValues", ({ parameters, id }) => {
  for (const p of parameters) {
    ay.parameters.set(p.name, p.value);
    for (const e of document.querySelectorAll(`[data-requested="${CSS.escape(p.name)}"]`)) {
      e.textContent = String(p.value);
    }
    if (p.name === "/coupling/mode" && $("coupling-mode-select")) $("coupling-mode-select").value = String(p.value);
  }
  const pending = id && pendingSets.get(id);
  if (pending) {
    pendingSets.delete(id);
    for (const n of pending.names) {
      if (!pending.refused.has(n)) {
        ay.refusals.delete(n);
        showRefusal(n, "");
        logLine(`${n} = ${ay.parameters.get(n)} accepted`);
      }
    }
  }
  layoutParams();
});
client.on("serviceCallResponse", ({ callId, data }) => {
  const c = pendingCalls.get(callId);
  if (!c) return;
  pendingCalls.delete(callId);
  let text;
  try {
    const r = c.reader.readMessage(data);
    text = `${c.service.name}: ${r.success ? "done" : "refused"}${r.message ? `: ${r.message}` : ""}`;
  } catch (e) {
    text = `${c.service.name}: answer does not decode: ${e}`;
  }
  c.done(text);
});
client.on("serviceCallFailure", ({ callId, message }) => {
  const c = pendingCalls.get(callId);
  if (!c) return;
  pendingCalls.delete(callId);
  c.done(`${c.service.name}: failed: ${message}`);
});

// maxRateHz (the bridge's extension of the subscribe op; FoxgloveClient.subscribe has no field for it): the plotted
// topics at PLOT_RATE_HZ, a 1 kHz topic shown as text at 10. These subscriptions are sent directly on the socket,
// their ids from a range of their own (FoxgloveClient numbers its own from 0). Topics published on a change (the
// monitor's safety/state) keep the bridge's default: a rate limit could hold back the last change.
let nextRatedId = 1 << 20;
function subscribe(topic, onMessage, maxRateHz = 0) {
  const c = ay.channels.get(topic);
  if (!c || c.subscribed) return false;
  c.subscribed = true;
  const reader = new MessageReader(parseDefinition(c.schema, { ros2: false }));
  let id;
  if (maxRateHz > 0) {
    id = nextRatedId++;
    ws.send(JSON.stringify({ op: "subscribe", subscriptions: [{ id, channelId: c.id, maxRateHz }] }));
  } else {
    id = client.subscribe(c.id);
  }
  readers.set(id, { topic, reader, onMessage });
  return true;
}

function callService(name, request, done) {
  const s = ay.services.get(name);
  if (!s) {
    done(`${name}: not offered by the bridge`);
    return;
  }
  const writer = new MessageWriter(parseDefinition(s.requestSchema, { ros2: false }));
  const reader = new MessageReader(parseDefinition(s.responseSchema, { ros2: false }));
  const callId = nextCallId++;
  pendingCalls.set(callId, { service: s, reader, done });
  client.sendServiceCallRequest({ serviceId: s.id, callId, encoding: "ros1", data: writer.writeMessage(request) });
}

function setParameter(name, value) {
  const id = `set-${nextRequest++}`;
  pendingSets.set(id, { names: [name], refused: new Set() });
  logLine(`set ${name} = ${value}`);
  client.setParameters([{ name, value }], id);
}

// A control that changes what the motor does asks first (reset, enable, recording).
function confirmThen(text, action) {
  const dialog = $("confirm");
  $("confirm-text").textContent = text;
  dialog.onclose = () => {
    if (dialog.returnValue === "ok") action();
  };
  dialog.returnValue = "";
  dialog.showModal();
}

function showRefusal(name, text) {
  for (const e of document.querySelectorAll(`[data-refusal="${CSS.escape(name)}"]`)) e.textContent = text;
}

// ------------------------------------------------------------------------------------------ plots

class Scope {
  // One uPlot over a scrolling window of WINDOW_S; `series` are [label, colour]. The monitor's limits are dashed
  // horizontal lines drawn by a draw hook (two points each, not a constant series of the window's every point) and
  // the y range includes them. What one redraw costs decides how many a loaded machine draws per second
  // (docs/performance.md): the points older than the window are dropped a second at a time, not per message, and
  // the x range is the window, so uPlot draws only the points in it.
  constructor(parent, title, unit, series, limits = []) {
    this.columns = [[], ...series.map(() => [])];
    this.limitStyles = limits; // [label, colour] of each limit line, in the order setLimits gives the values
    this.limits = [];
    this.dirty = false;
    const opts = {
      title: limits.length ? `${title} (dashed: ${limits.map(([l]) => l).filter(Boolean).join(", ")})` : title,
      width: 400, height: 170,
      scales: {
        x: { time: false, range: (u, min, max) => (max == null ? [0, WINDOW_S] : [max - WINDOW_S, max]) },
        y: { range: (u, min, max) => this.yRange(min, max) },
      },
      axes: [{ label: "t [s]" }, { label: unit }],
      legend: { live: false },
      series: [{}, ...series.map(([label, stroke]) => ({ label, stroke, width: 1.5 }))],
      hooks: { draw: [(u) => this.drawLimits(u)] },
    };
    this.plot = new uPlot(opts, this.columns, parent);
  }
  yRange(min, max) {
    let lo = min;
    let hi = max;
    for (const v of this.limits) {
      if (Number.isFinite(v)) {
        lo = lo == null ? v : Math.min(lo, v);
        hi = hi == null ? v : Math.max(hi, v);
      }
    }
    if (lo == null) return [-0.05, 0.05];
    // uPlot spans 0..100 for a constant series: keep a small span around a yoke at rest instead.
    return hi - lo < 1e-3 ? [lo - 0.05, hi + 0.05] : [lo, hi];
  }
  drawLimits(u) {
    const { ctx } = u;
    const { left, width } = u.bbox;
    ctx.save();
    ctx.lineWidth = 1;
    ctx.setLineDash([6, 4]);
    this.limits.forEach((v, i) => {
      if (!Number.isFinite(v)) return;
      const y = Math.round(u.valToPos(v, "y", true)) + 0.5;
      ctx.strokeStyle = this.limitStyles[i][1];
      ctx.beginPath();
      ctx.moveTo(left, y);
      ctx.lineTo(left + width, y);
      ctx.stroke();
    });
    ctx.restore();
  }
  push(t, a, b) {
    const [x, ca, cb] = this.columns;
    if (x.length && t < x[x.length - 1]) this.columns.forEach((c) => (c.length = 0)); // the clock restarted
    x.push(t);
    ca.push(a);
    cb.push(b);
    if (x[0] < t - WINDOW_S - 1) {
      let drop = 0;
      while (drop < x.length && x[drop] < t - WINDOW_S) drop++;
      for (const c of this.columns) c.splice(0, drop);
    }
    this.dirty = true;
  }
  setLimits(values) {
    this.limits = values;
    this.dirty = true;
  }
  draw() {
    if (!this.dirty) return false;
    this.dirty = false;
    // batch: uPlot draws now, not in a microtask after this task (which the page's drawing time would not count)
    this.plot.batch(() => this.plot.setData(this.columns));
    return true;
  }
}

// ------------------------------------------------------------------------------------------ a yoke

function yokeNames() {
  const names = [];
  for (const topic of ay.channels.keys()) {
    const m = /^\/([^/]+)\/hw\/state$/.exec(topic);
    if (m) names.push(m[1]);
  }
  return names;
}

function makeYoke(name) {
  const ns = `/${name}`;
  const panel = el("section", { class: "panel yoke", id: `yoke-${name}` });
  panel.append(el("h2", {}, name));
  const plots = el("div", { class: "plots" });
  panel.append(plots);
  const y = {
    name,
    position: new Scope(plots, "θref and θy", "rad", [["θref", "#2471a3"], ["θy", "#e67e22"]]),
    torque: new Scope(plots, "torque", "N·m", [["applied", "#2471a3"], ["measured C_mes", "#27ae60"]],
      [["±clamp", "#c0392b"], ["", "#c0392b"]]),
    current: new Scope(plots, "motor current", "A", [["i", "#8e44ad"], ["rms", "#7f8c8d"]],
      [["±peak", "#c0392b"], ["", "#c0392b"], ["±continuous", "#e67e22"], ["", "#e67e22"]]),
    limits: null, safety: null, current_rms: null, hw: null, controller: null,
  };
  y.scopes = [y.position, y.torque, y.current];
  const status = el("div", { class: "row" });
  const field = (label, key) => {
    const b = el("b", { "data-field": `${ns}/${key}` }, "–");
    status.append(el("span", {}, `${label}: `, b));
    return b;
  };
  y.drive = field("drive", "drive");
  y.faults = field("fault bits", "faults");
  y.monitor = field("monitor", "monitor");
  y.cycle = field("cycle", "cycle");
  panel.append(status);
  y.trip = el("div", { class: "refusal", "data-field": `${ns}/trip` });
  panel.append(y.trip);

  const actions = el("div", { class: "row" });
  const result = el("span", { class: "muted", "data-field": `${ns}/action` });
  const action = (label, text, fn) => {
    const b = el("button", { "data-action": `${ns}/${label}` }, label);
    b.onclick = () => confirmThen(text, fn);
    actions.append(b);
  };
  const answered = (t) => {
    result.textContent = t;
    logLine(t, t.includes("refused") || t.includes("failed") ? "warn" : "info");
  };
  action("reset trip", `Reset the latched trip of ${name}? The drive stays disabled until enabled.`,
    () => callService(`${ns}/safety/reset`, {}, answered));
  action("enable", `Enable the drive of ${name}? The yoke will move under the admittance.`,
    () => callService(`${ns}/hw/enable`, { data: true }, answered));
  action("disable", `Disable the drive of ${name} (zero torque)?`,
    () => callService(`${ns}/hw/enable`, { data: false }, answered));
  actions.append(result);
  panel.append(actions);

  const imp = el("div", { class: "params" });
  imp.append(el("h3", {}, "impedance (in force after smoothing / requested)"));
  for (const [p, unit] of IMPEDANCE) imp.append(paramInput(`${ns}/controller/${p}`, p, unit, p !== "smoothing_time"));
  panel.append(imp);
  y.feel = el("div", { class: "row muted", "data-field": `${ns}/feel` }, "force feel: no profile (feel_state not published)");
  panel.append(y.feel);
  $("yokes").append(panel);

  // The plotted topics: a message is only pushed to its plots and kept; its text (drive state, fault bits, cycle,
  // the impedance in force) is shown by showText, every TEXT_PERIOD_MS: a text that changes at 40 Hz per topic made
  // the browser lay the page out and paint it again 80 times a second (docs/performance.md).
  subscribe(`${ns}/hw/state`, (m) => {
    const t = seconds(m.header.stamp);
    ay.time = t;
    y.torque.push(t, m.torque_applied, m.torque_measured);
    y.current.push(t, m.motor_current, y.current_rms);
    y.hw = m;
  }, PLOT_RATE_HZ);
  const inForce = ["Ja", "Da", "Ka"].map((p) => panel.querySelector(`[data-inforce="${CSS.escape(`${ns}/controller/${p}`)}"]`));
  subscribe(`${ns}/controller/state`, (m) => {
    const t = seconds(m.header.stamp);
    y.position.push(t, m.theta_ref, m.theta_ref - m.tracking_error); // θy = θref − (θref − θy), same sample
    y.controller = m;
  }, PLOT_RATE_HZ);
  y.showText = () => {
    const m = y.hw;
    if (m) {
      setText(y.drive, DRIVE_STATES[m.drive_state] ?? String(m.drive_state));
      setClass(y.drive, m.drive_state === 1 ? "ok" : m.drive_state === 2 ? "bad" : "warn");
      const bits = FAULT_BITS.filter(([b]) => m.fault_bits & b).map(([, n]) => n);
      setText(y.faults, bits.length ? bits.join(", ") : "none");
      setText(y.cycle, String(m.cycle));
    }
    const c = y.controller;
    if (c) [c.Ja, c.Da, c.Ka].forEach((v, i) => setText(inForce[i], fmt(v, 4)));
  };
  subscribe(`${ns}/safety/state`, (m) => {
    y.safety = m;
    y.current_rms = m.current_rms;
    setText(y.monitor, m.tripped ? "TRIPPED" : "ok");
    setClass(y.monitor, m.tripped ? "bad" : "ok");
    setText(y.trip, m.tripped
      ? `trip: ${REASONS[m.reason] ?? m.reason} at t = ${fmt(seconds(m.header.stamp), 3)} s (cycle ${m.cycle}), ` +
        `latency ${m.latency_cycles} cycles: ${m.detail}`
      : "");
  });
  subscribe(`${ns}/hw/configuration`, (m) => {
    try {
      const c = yaml.load(m.data);
      y.limits = {
        clamp: c.torque_limit, peak: c.safety?.peak_current, continuous: c.safety?.continuous_current,
      };
      y.torque.setLimits([y.limits.clamp, -y.limits.clamp]);
      y.current.setLimits([y.limits.peak, -y.limits.peak, y.limits.continuous, -y.limits.continuous]);
    } catch (e) {
      logLine(`${ns}/hw/configuration: not YAML: ${e}`, "error");
    }
  });
  subscribe(`${ns}/controller/feel_state`, (m) => {
    y.feel.className = "row";
    setText(y.feel, `force feel: profile ${m.profile}${m.on_safe_profile ? " (safe profile: flight link stale)" : ""}` +
      `, blend ${fmt(m.blend, 2)}, autopilot ${m.autopilot} (${fmt(m.autopilot_weight, 2)}), trim ${fmt(m.trim_neutral, 3)} rad, ` +
      `q ${fmt(m.dynamic_pressure, 0)} Pa, gradient ×${fmt(m.gradient_scale, 2)}, damping ×${fmt(m.damping_scale, 2)}`);
  });
  return y;
}

// One parameter: its value in force (from the state topic, when there is one), the value requested (the node's
// parameter), an input, and the refusal text of the last request.
function paramInput(name, label, unit, hasInForce) {
  const row = el("div", { class: "param" });
  row.append(el("label", {}, `${label} [${unit}]`));
  row.append(hasInForce ? el("b", { "data-inforce": name, title: "in force" }, "–") : el("span"));
  row.append(el("span", { class: "muted", "data-requested": name, title: "requested" }, "–"));
  const input = el("input", { type: "number", step: "any", "data-param": name });
  const button = el("button", { "data-set": name }, "set");
  button.onclick = () => {
    const v = Number(input.value);
    if (input.value.trim() === "" || !Number.isFinite(v)) {
      showRefusal(name, `${input.value}: not a number`);
      return;
    }
    setParameter(name, v);
  };
  input.onkeydown = (e) => {
    if (e.key === "Enter") button.click();
  };
  row.append(input, button, el("span", { class: "refusal", "data-refusal": name }));
  return row;
}

function layoutParams() {
  const box = $("coupling-params");
  if (box.childElementCount || !ay.parameters.has("/coupling/mode")) return;
  const select = el("select", { id: "coupling-mode-select", "data-param": "/coupling/mode" },
    ...COUPLING_MODES.map((m, i) => el("option", { value: String(i) }, m)));
  select.value = String(ay.parameters.get("/coupling/mode"));
  const set = el("button", { "data-set": "/coupling/mode" }, "set mode");
  set.onclick = () => setParameter("/coupling/mode", Number(select.value));
  box.append(el("div", { class: "param" }, el("label", {}, "mode"), select, set,
    el("span", { class: "refusal", "data-refusal": "/coupling/mode" })));
  for (const [p, unit] of COUPLING_GAINS) box.append(paramInput(`/coupling/${p}`, p, unit, false));
  for (const [name, value] of ay.parameters) {
    for (const e of document.querySelectorAll(`[data-requested="${CSS.escape(name)}"]`)) e.textContent = String(value);
  }
}

let subscribedCommon = false;
function layout() {
  for (const name of yokeNames()) if (!ay.yokes.has(name)) ay.yokes.set(name, makeYoke(name));
  if (!subscribedCommon && ay.channels.has("/coupling/state")) {
    subscribedCommon = true;
    subscribe("/coupling/state", (m) => {
      setText($("coupling-mode"), COUPLING_MODES[m.mode] ?? String(m.mode));
      setText($("coupling-requested"), COUPLING_MODES[m.requested_mode] ?? String(m.requested_mode));
      setText($("coupling-link"), m.link_healthy ? "healthy" : "LOST");
      setText($("coupling-dual"), m.dual_input ? "YES" : "no");
      setText($("coupling-priority"), m.priority || "none");
      setText($("coupling-alert"), m.alert);
    }, 10); // a 1 kHz topic shown as text: 10 per second
    client.getParameters([], "initial");
    client.subscribeParameterUpdates([...ay.yokes.keys()].flatMap((y) =>
      IMPEDANCE.map(([p]) => `/${y}/controller/${p}`)).concat(["/coupling/mode", ...COUPLING_GAINS.map(([p]) => `/coupling/${p}`)]));
  }
  // The bridge's own recording control: its ~recording topic and ~record service (`/bridge/...` by default).
  const recordingTopic = [...ay.channels.values()].find((c) => /\/recording$/.test(c.topic) && c.schemaName === "std_msgs/String");
  if (recordingTopic) {
    subscribe(recordingTopic.topic, (m) => {
      ay.recording = m.data;
      $("recording-state").textContent = m.data ? `recording: ${m.data}` : "recording: off";
    });
  }
  ay.recordService = [...ay.services.keys()].find((n) => /\/record$/.test(n)) ?? null;
  $("record-start").disabled = !ay.recordService;
  $("record-stop").disabled = !ay.recordService;
}

for (const [id, on] of [["record-start", true], ["record-stop", false]]) {
  const b = $(id);
  b.onclick = () => confirmThen(b.dataset.confirm, () => callService(ay.recordService, { data: on }, (t) => {
    $("recording-answer").textContent = t;
    logLine(t, t.includes("refused") || t.includes("failed") ? "warn" : "info");
  }));
}

// The redraw: the plots that got data since the last one are redrawn (uPlot draws them at once: batch), the text
// of the plotted topics every TEXT_PERIOD_MS. ay.frames counts the redraws that drew new data, ay.presented the
// animation frames that followed one (what reached the screen), ay.ticks the redraw loop's turns.
let lastText = 0;
let framePending = false;
function frame() {
  ay.ticks += 1;
  const t0 = performance.now();
  let drew = false;
  // Not while the last redraw waits for its animation frame: a second one before it would never be seen (a page
  // short of CPU drew 32 updates per second of which 26 reached the screen), the data it would draw waits for the
  // next. A hidden page, whose animation frames stop, stops drawing until it is shown again.
  if (!framePending) for (const y of ay.yokes.values()) for (const s of y.scopes) drew = s.draw() || drew;
  if (drew) {
    ay.frames += 1;
    ay.drawMs += performance.now() - t0;
    if (!framePending) {
      framePending = true;
      requestAnimationFrame(() => {
        framePending = false;
        ay.presented += 1;
      });
    }
  }
  if (t0 - lastText >= TEXT_PERIOD_MS) {
    lastText = t0;
    for (const y of ay.yokes.values()) y.showText();
    setText($("clock"), `t = ${fmt(ay.time, 1)} s`);
  }
  return t0;
}
const postTask = globalThis.scheduler?.postTask?.bind(globalThis.scheduler);
function drawLoop() {
  let t0 = performance.now();
  try {
    t0 = frame();
  } finally { // the next turn whatever this one threw, as setInterval would
    const delay = Math.max(0, DRAW_PERIOD_MS - (performance.now() - t0));
    postTask(drawLoop, { priority: "user-blocking", delay }).catch((e) => logLine(`redraw: ${e}`, "error"));
  }
}
ay.drawScheduler = postTask ? "scheduler.postTask user-blocking" : "setInterval";
if (postTask) drawLoop();
else setInterval(frame, DRAW_PERIOD_MS);
