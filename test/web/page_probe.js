// Injected into a page before its own scripts (open_consoles.mjs --probe): what the browser gives the page, measured
// independently of the page's code. window.__probe: ticks of a 20 ms setInterval and the gaps between them [ms],
// requestAnimationFrame callbacks, long tasks (PerformanceObserver 'longtask': main-thread tasks over 50 ms) and
// their total duration, WebSocket message events and how many came less than 1 ms after the previous one, and the
// page's visibility. reset() starts a new window; report() summarizes it.
(() => {
  const p = { t0: performance.now(), ticks: 0, gaps: [], last: 0, raf: 0, longTasks: 0, longMs: 0, ws: 0, wsBunched: 0, lastWs: 0 };
  window.__probe = p;
  setInterval(() => {
    const t = performance.now();
    if (p.last) p.gaps.push(t - p.last);
    p.last = t;
    p.ticks += 1;
  }, 20);
  const raf = () => {
    p.raf += 1;
    requestAnimationFrame(raf);
  };
  requestAnimationFrame(raf);
  try {
    new PerformanceObserver((list) => {
      for (const e of list.getEntries()) {
        p.longTasks += 1;
        p.longMs += e.duration;
      }
    }).observe({ type: "longtask", buffered: true });
  } catch (e) {
    p.longTasks = -1; // not supported
  }
  const WS = window.WebSocket;
  window.WebSocket = class extends WS {
    constructor(...a) {
      super(...a);
      this.addEventListener("message", () => {
        const t = performance.now();
        p.ws += 1;
        if (t - p.lastWs < 1) p.wsBunched += 1;
        p.lastWs = t;
      });
    }
  };
  p.reset = () => {
    Object.assign(p, { t0: performance.now(), ticks: 0, gaps: [], raf: 0, longTasks: Math.max(0, p.longTasks) && 0, longMs: 0, ws: 0, wsBunched: 0 });
  };
  p.report = () => {
    const s = (performance.now() - p.t0) / 1000;
    const g = [...p.gaps].sort((a, b) => a - b);
    const q = (f) => (g.length ? Math.round(10 * g[Math.min(g.length - 1, Math.floor(f * g.length))]) / 10 : null);
    const r = (x) => Math.round(10 * x) / 10;
    return {
      window_s: r(s), timer_ticks_per_s: r(p.ticks / s), tick_gap_ms: { p50: q(0.5), p99: q(0.99), max: q(1) },
      raf_per_s: r(p.raf / s), long_tasks: p.longTasks, long_task_ms_per_s: r(p.longMs / s),
      ws_messages_per_s: r(p.ws / s), ws_bunched_fraction: p.ws ? Math.round((100 * p.wsBunched) / p.ws) / 100 : 0,
      visibility: document.visibilityState, focus: document.hasFocus(),
    };
  };
})();
