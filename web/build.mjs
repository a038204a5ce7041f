// Bundles the console (src/console.js with uPlot and the Foxglove WebSocket client and ros1 decoder from npm) into
// dist/ for the bridge to serve; run by `npm ci` (the "prepare" script) and `npm run build`. No CDN: the page loads
// only what the bridge serves from this directory.
import { build } from "esbuild";
import { copyFileSync, mkdirSync, writeFileSync } from "node:fs";
import { dirname, join } from "node:path";
import { fileURLToPath } from "node:url";

const here = dirname(fileURLToPath(import.meta.url));
mkdirSync(join(here, "dist"), { recursive: true });
await build({
  entryPoints: [join(here, "src", "console.js")],
  bundle: true,
  format: "iife",
  target: ["chrome90", "firefox90"],
  outfile: join(here, "dist", "console.js"),
  minify: process.env.AY_WEB_MINIFY !== "0", // AY_WEB_MINIFY=0: names kept, for a CPU profile; minified: half the bytes to parse: a page loads and connects sooner on a loaded machine
  sourcemap: false,
  legalComments: "eof",
  logLevel: "warning",
});
copyFileSync(join(here, "node_modules", "uplot", "dist", "uPlot.min.css"), join(here, "dist", "uPlot.min.css"));
// npm's tree is no part of the catkin package: catkin_lint (scripts/test.sh's check) would report its executables.
writeFileSync(join(here, "node_modules", "CATKIN_IGNORE"), "");
