// The viewer's frame rate while dragging, two builds side by side (issue 28): starts `voxel serve`
// from each binary on the same dataset, then in one headless Chromium drags the view at 1280 x 720
// for a few seconds on each in turn (interleaved, the order alternating each round), and prints the
// frames shown per second of each and their ratio, with where a moving frame's time went (from the
// page: request to response headers, headers to body, X-Voxel-Queue/Render/Encode-Ms).
// usage: node viewer_drag_bench.mjs VOXEL_A VOXEL_B MAKE_DATASET_BINARY [ROUNDS] [DRAG_MS]
// (bench/scripts/viewer_drag.sh runs it: from tests/server, where playwright-core is installed)
import { chromium } from "playwright-core";
import { spawn, execFileSync } from "node:child_process";
import { mkdtempSync, rmSync, mkdirSync, writeFileSync } from "node:fs";
import { loadavg } from "node:os";

const [voxelA, voxelB, makeDataset, roundsArg, dragArg] = process.argv.slice(2);
if (!voxelA || !voxelB || !makeDataset) {
  console.error("usage: node viewer_drag_bench.mjs VOXEL_A VOXEL_B MAKE_DATASET_BINARY [ROUNDS] [DRAG_MS]");
  process.exit(2);
}
const rounds = Number(roundsArg || 5), dragMs = Number(dragArg || 3000);
const work = mkdtempSync("/tmp/voxel-viewer-bench-");
mkdirSync(`${work}/datasets`);
execFileSync(makeDataset, [`${work}/datasets/hills`]);
writeFileSync(`${work}/serve.json`, JSON.stringify({
  limits: { queue_wait_ms: 10000 }, lanes: { interactive: { queue_wait_ms: 10000, deadline_ms: 20000 } },
}));

const servers = [];
function startServer(binary) {
  return new Promise((resolve, reject) => {
    const s = spawn(binary, ["serve", "--config", `${work}/serve.json`, "--bind", "127.0.0.1", "--port", "0",
                             "--datasets", `${work}/datasets`],
                    { stdio: ["ignore", "pipe", "ignore"], env: { ...process.env, VOXEL_LOG_LEVEL: "warn" } });
    servers.push(s);
    let out = "";
    s.stdout.on("data", (d) => {
      out += d;
      const m = out.match(/listening on http:\/\/[^:]+:(\d+)\//);
      if (m) resolve(`http://127.0.0.1:${m[1]}/`);
    });
    s.on("exit", (code) => reject(new Error(`${binary} serve exited with ${code}`)));
  });
}

// Records each render request's times in the page: fetch called, headers in, body read.
const instrument = () => {
  const fetch0 = window.fetch;
  window.renderLog = [];
  window.moves = 0;
  window.addEventListener("pointermove", () => ++window.moves, true);
  window.fetch = (url, ...rest) => {
    if (!String(url).includes("/v1/render?")) return fetch0(url, ...rest);
    const e = { url: String(url), t0: performance.now() };
    window.renderLog.push(e);
    return fetch0(url, ...rest).then((res) => {
      e.headers = performance.now();
      for (const k of ["render", "encode", "queue"]) e[k] = Number(res.headers.get(`x-voxel-${k}-ms`) || NaN);
      const f = res.blob.bind(res);
      res.blob = () => f().then((b) => {
        e.body = performance.now();
        e.bytes = b.size;
        const t = performance.getEntriesByName(new URL(e.url, location.href).href).pop();
        if (t) Object.assign(e, { reqStart: t.requestStart, resStart: t.responseStart, resEnd: t.responseEnd });
        return b;
      });
      return res;
    });
  };
};

const median = (a) => { const s = [...a].sort((x, y) => x - y); return s.length ? s[Math.floor(s.length / 2)] : NaN; };

async function dragOnce(context, base) {
  const page = await context.newPage();
  await page.addInitScript(instrument);
  await page.setViewportSize({ width: 1280, height: 720 });
  await page.goto(`${base}?dataset=hills&x=150&y=190&alt=150&heading=0&pitch=-20`);
  await page.waitForFunction(() => document.getElementById("view").dataset.state === "rest", null, { timeout: 20000 });
  await page.waitForTimeout(300);
  await page.mouse.move(640, 360);
  await page.mouse.down();
  const frames = () => page.evaluate(() => Number(document.getElementById("view").dataset.frames || 0));
  const m0 = await page.evaluate(() => window.moves);
  let sentMoves = 0;
  const f0 = await frames(), logStart = await page.evaluate(() => window.renderLog.length);
  const start = Date.now();
  for (let i = 0; Date.now() - start < dragMs; ++i) {
    ++sentMoves;
    await page.mouse.move(640 + 200 * Math.sin(i / 15), 360 + 40 * Math.sin(i / 40));
    await page.waitForTimeout(8);
  }
  const ms = Date.now() - start, shown = (await frames()) - f0;
  const moves = (await page.evaluate(() => window.moves)) - m0;
  await page.mouse.up();
  const log = (await page.evaluate(() => window.renderLog)).slice(logStart).filter((e) => e.url.includes("budget_ms=") && e.body);
  await page.close();
  const gaps = log.slice(1).map((e, i) => e.t0 - log[i].body);
  return {
    fps: shown / (ms / 1000), input: sentMoves / (ms / 1000), events: moves / (ms / 1000), gap: median(gaps), sent: log.length / (ms / 1000),
    net: median(log.map((e) => e.reqStart - e.t0)),
    server: median(log.map((e) => e.resStart - e.reqStart - e.queue - e.render - e.encode)),
    ipc: median(log.map((e) => e.body - e.resEnd)),
    toHeaders: median(log.map((e) => e.headers - e.t0)), toBody: median(log.map((e) => e.body - e.headers)),
    queue: median(log.map((e) => e.queue)), render: median(log.map((e) => e.render)),
    encode: median(log.map((e) => e.encode)), budget: median(log.map((e) => Number(new URL(e.url, "http://h").searchParams.get("budget_ms")))), kb: median(log.map((e) => e.bytes / 1024)),
  };
}

const fmt = (r) => `${r.fps.toFixed(1)} fps (median moving frame: headers ${r.toHeaders.toFixed(1)} ms, body +${r.toBody.toFixed(1)}; ` +
  `budget_ms ${r.budget}, queue ${r.queue.toFixed(1)}, render ${r.render.toFixed(1)}, encode ${r.encode.toFixed(1)}; ${r.kb.toFixed(0)} KB; ` +
  `fetch to request ${r.net.toFixed(1)}, server beyond its work ${r.server.toFixed(1)}, response end to body read ` +
  `${r.ipc.toFixed(1)}; body to next fetch ${r.gap.toFixed(1)}; ${r.sent.toFixed(1)} moving requests/s; mouse moves ` +
  `${r.input.toFixed(1)}/s sent, ${r.events.toFixed(1)}/s pointermove events)`;
let dir;
try {
  const bases = [await startServer(voxelA), await startServer(voxelB)];
  dir = mkdtempSync("/tmp/voxel-chromium-bench-");
  const context = await chromium.launchPersistentContext(dir, {
    executablePath: "/usr/bin/chromium", headless: true,
    args: ["--no-sandbox", "--disable-gpu", "--disable-background-networking"],
  });
  const fps = [[], []];
  for (let r = 0; r < rounds; ++r) {
    for (const k of r % 2 ? [1, 0] : [0, 1]) {
      const load = loadavg()[0];
      const res = await dragOnce(context, bases[k]);
      fps[k].push(res.fps);
      console.log(`round ${r + 1} ${k ? "B" : "A"}: ${fmt(res)} at load ${load.toFixed(1)}`);
    }
  }
  await context.close();
  const ratios = fps[0].map((a, i) => fps[1][i] / a);
  console.log(`figure: A ${median(fps[0]).toFixed(1)} fps, B ${median(fps[1]).toFixed(1)} fps (medians of ${rounds}); ` +
              `B/A per round ${ratios.map((x) => x.toFixed(2)).join(" ")}, median ${median(ratios).toFixed(2)}`);
} finally {
  for (const s of servers) s.kill("SIGTERM");
  rmSync(work, { recursive: true, force: true });
  if (dir) rmSync(dir, { recursive: true, force: true });
}
