// A real web-map client on the tiles: MapLibre GL JS (vendored, served by the server at
// /web/maplibre-gl.js) in Debian's headless Chromium loads the dataset's TileJSON as a raster
// source, renders, and its pixels match the tile's; then the Terrain-RGB TileJSON as a raster-dem
// source with terrain on: the terrain's elevation at the centre is /point's height, and the
// picture changes with the terrain's exaggeration. Nothing is fetched from outside the server and
// no console error is logged. The minimap of the viewer (GET /) is drawn from the tiles.
// usage: node maplibre_test.mjs VOXEL_BINARY MAKE_DATASET_BINARY
import { chromium } from "playwright-core";
import { spawn, execFileSync } from "node:child_process";
import { mkdtempSync, rmSync, mkdirSync, writeFileSync } from "node:fs";

const [voxel, makeDataset] = process.argv.slice(2);
if (!voxel || !makeDataset) {
  console.error("usage: node maplibre_test.mjs VOXEL_BINARY MAKE_DATASET_BINARY");
  process.exit(2);
}
const watchdog = setTimeout(() => { console.error("FAIL: timed out after 170 s"); process.exit(1); }, 170000);

const work = mkdtempSync("/tmp/voxel-maplibre-test-");
mkdirSync(`${work}/datasets`);
execFileSync(makeDataset, [`${work}/datasets/utm`, "--utm"]);
// A web map asks for a screenful of tiles at once (MapLibre: up to 16 in flight): queues with room
// for them, and waits long enough for this machine's software WebGL and shared cores.
writeFileSync(`${work}/serve.json`, JSON.stringify({
  limits: { max_queued_renders: 64, queue_wait_ms: 20000 },
  lanes: { interactive: { max_queued: 64, queue_wait_ms: 20000, deadline_ms: 30000 } },
}));

let server, browser;
const failures = [];
const check = (ok, what) => { console.log(`${ok ? "ok  " : "FAIL"} ${what}`); if (!ok) failures.push(what); };

function startServer() {
  return new Promise((resolve, reject) => {
    server = spawn(voxel, ["serve", "--config", `${work}/serve.json`, "--bind", "127.0.0.1", "--port", "0", "--datasets", `${work}/datasets`],
                   { stdio: ["ignore", "pipe", "ignore"], env: { ...process.env, VOXEL_LOG_LEVEL: "warn" } });
    let out = "";
    server.stdout.on("data", (d) => {
      out += d;
      const m = out.match(/listening on http:\/\/[^:]+:(\d+)\//);
      if (m) resolve(Number(m[1]));
    });
    server.on("exit", (code) => reject(new Error(`voxel serve exited with ${code}`)));
  });
}

// In the page: the map's canvas as RGBA bytes (the map keeps its drawing buffer).
const mapPixels = (page) => page.evaluate(() => {
  const src = window.map.getCanvas(), c = document.createElement("canvas");
  c.width = src.width; c.height = src.height;
  const g = c.getContext("2d");
  g.drawImage(src, 0, 0);
  return { w: c.width, h: c.height, data: Array.from(g.getImageData(0, 0, c.width, c.height).data) };
});
// Resolves once the map has drawn with every tile loaded (a repaint is asked for, so an idle map
// answers too); false after 30 s.
const settle = (page) => page.evaluate(() => new Promise((resolve) => {
  const timer = setTimeout(() => resolve(false), 30000);
  window.map.once("idle", () => { clearTimeout(timer); resolve(true); });
  window.map.triggerRepaint();
}));
const t0 = Date.now();
const step = (what) => console.log(`     ${((Date.now() - t0) / 1000).toFixed(1)} s: ${what}`);

try {
  const port = await startServer();
  const base = `http://127.0.0.1:${port}`;
  browser = await chromium.launch({
    executablePath: "/usr/bin/chromium",
    headless: true,
    // WebGL by SwiftShader (no GPU on the test machines).
    args: ["--no-sandbox", "--use-angle=swiftshader", "--enable-unsafe-swiftshader", "--ignore-gpu-blocklist",
           "--disable-background-networking"],
  });
  const page = await browser.newPage({ viewport: { width: 256, height: 256 }, deviceScaleFactor: 1 });
  const errors = [], external = [];
  // The browser's own favicon.ico request (a 404 on this server) is not the map's.
  const consoleError = (m) => { if (m.type() === "error" && !m.location().url.endsWith("/favicon.ico")) errors.push(`${m.text()} (${m.location().url})`); };
  page.on("console", consoleError);
  page.on("pageerror", (e) => errors.push(e.message));
  const failed = [];
  page.on("response", (r) => { if (r.status() >= 400) failed.push(`${r.status()} ${r.url()}`); });
  page.on("request", (r) => {
    const u = r.url();
    if (!u.startsWith(base) && !u.startsWith("blob:") && !u.startsWith("data:")) external.push(u);
  });
  await page.goto(`${base}/healthz`);
  await page.setContent(`<!doctype html><html><head>
    <link rel="stylesheet" href="${base}/web/maplibre-gl.css"><script src="${base}/web/maplibre-gl.js"></script>
    <style>html, body, #map { margin: 0; width: 256px; height: 256px; }</style></head>
    <body><div id="map"></div></body></html>`);
  const tilejson = await (await fetch(`${base}/v1/datasets/utm/tilejson.json`)).json();
  const [lon, lat] = [tilejson.center[0], tilejson.center[1]];
  const zoom = tilejson.maxzoom;

  // 1. The colour tiles as a raster source, north-up at the TileJSON's maxzoom, integral: the
  //    map shows the tiles 1:1, so its centre pixel is the tile's pixel at the centre.
  await page.evaluate(({ base, lon, lat, zoom }) => {
    window.map = new maplibregl.Map({
      container: "map", center: [lon, lat], zoom, fadeDuration: 0, attributionControl: false,
      canvasContextAttributes: { preserveDrawingBuffer: true },
      style: { version: 8,
               sources: { color: { type: "raster", url: `${base}/v1/datasets/utm/tilejson.json`, tileSize: 256 } },
               layers: [{ id: "bg", type: "background", paint: { "background-color": "#000000" } },
                        { id: "color", type: "raster", source: "color", paint: { "raster-fade-duration": 0 } }] },
    });
  }, { base, lon, lat, zoom });
  check(await settle(page), "the raster map settles");
  step("raster map drawn");
  const flat = await mapPixels(page);
  let lit = 0;
  for (let i = 0; i < flat.data.length; i += 4) if (flat.data[i] + flat.data[i + 1] + flat.data[i + 2] > 0) ++lit;
  check(lit > flat.w * flat.h * 0.5, `the raster layer covers the map (${lit} of ${flat.w * flat.h} pixels lit)`);
  // The tile's own pixel at the centre, decoded in the page.
  const n = 2 ** zoom;
  const tx = (lon + 180) / 360 * n, ty = (1 - Math.asinh(Math.tan(lat * Math.PI / 180)) / Math.PI) / 2 * n;
  const tileUrl = `${base}/v1/datasets/utm/tiles/${zoom}/${Math.floor(tx)}/${Math.floor(ty)}.png`;
  const want = await page.evaluate(async ({ url, px, py }) => {
    const bmp = await createImageBitmap(await (await fetch(url)).blob());
    const c = document.createElement("canvas"); c.width = 256; c.height = 256;
    const g = c.getContext("2d"); g.drawImage(bmp, 0, 0);
    return Array.from(g.getImageData(px, py, 1, 1).data);
  }, { url: tileUrl, px: Math.floor((tx % 1) * 256), py: Math.floor((ty % 1) * 256) });
  const at = ((flat.h / 2) * flat.w + flat.w / 2) * 4;
  const got = flat.data.slice(at, at + 3);
  const diff = Math.max(...[0, 1, 2].map((k) => Math.abs(got[k] - want[k])));
  // Up to half a pixel between where the map's centre falls and the tile pixel chosen, on colours
  // that change by at most ~3 a pixel (the hills' slope in the colour ramp): bound 8.
  check(diff <= 8, `the map's centre pixel ${got} is the tile's ${want.slice(0, 3)} (max difference ${diff})`);

  // 2. Terrain-RGB as a raster-dem source with terrain on, pitched.
  await page.evaluate(({ base }) => {
    window.map.addSource("dem", { type: "raster-dem", url: `${base}/v1/datasets/utm/tilejson.json?layer=terrain-rgb`,
                                  tileSize: 256, encoding: "mapbox" });
    window.map.setTerrain({ source: "dem", exaggeration: 1 });
    window.map.jumpTo({ pitch: 60, bearing: 30, zoom: window.map.getZoom() - 1 });
  }, { base });
  check(await settle(page), "the terrain map settles");
  step("terrain drawn");
  const elevation = await page.evaluate(({ lon, lat }) => window.map.queryTerrainElevation([lon, lat]), { lon, lat });
  const point = await (await fetch(`${base}/v1/datasets/utm/point?lat=${lat}&lon=${lon}`)).json();
  // MapLibre samples the DEM tile of its own zoom bilinearly; 0.05 m Terrain-RGB step plus the
  // hills' change over a 38 m DEM pixel (about 2 m): bound 3 m.
  check(elevation !== null && Math.abs(elevation - point.height_m) <= 3,
        `terrain elevation at the centre ${elevation} m is /point's ${point.height_m} m`);
  const low = await mapPixels(page);
  await page.evaluate(() => window.map.setTerrain({ source: "dem", exaggeration: 40 }));
  check(await settle(page), "the exaggerated terrain settles");
  step("exaggerated terrain drawn");
  const high = await mapPixels(page);
  let changed = 0, litLow = 0;
  for (let i = 0; i < low.data.length; i += 4) {
    if (low.data[i] + low.data[i + 1] + low.data[i + 2] > 0) ++litLow;
    if (Math.abs(low.data[i] - high.data[i]) + Math.abs(low.data[i + 1] - high.data[i + 1]) > 24) ++changed;
  }
  check(litLow > low.w * low.h * 0.2, `with terrain the map still shows the tiles (${litLow} pixels lit)`);
  check(changed > low.w * low.h * 0.05, `exaggeration 1 -> 40 changes the picture (${changed} pixels)`);

  // 3. The viewer's minimap of a georeferenced dataset is drawn from the tiles.
  const viewer = await browser.newPage({ viewport: { width: 800, height: 600 } });
  const tileRequests = [];
  viewer.on("request", (r) => { if (r.url().includes("/v1/datasets/utm/tiles/")) tileRequests.push(r.url()); });
  viewer.on("pageerror", (e) => errors.push(e.message));
  viewer.on("console", consoleError);
  viewer.on("response", (r) => { if (r.status() >= 400) failed.push(`${r.status()} ${r.url()}`); });
  await viewer.goto(`${base}/?dataset=utm`);
  const drawn = await viewer.waitForFunction(() => {
    const c = document.getElementById("map"), g = c.getContext("2d");
    const d = g.getImageData(0, 0, c.width, c.height).data;
    let lit = 0;
    for (let i = 0; i < d.length; i += 4) if (d[i + 3] > 0) ++lit;
    return lit > c.width * c.height * 0.3;
  }, null, { timeout: 20000 }).then(() => true, () => false);
  step("viewer minimap");
  check(drawn && tileRequests.length > 0, `the viewer's minimap is drawn from ${tileRequests.length} web-map tile(s)`);

  check(external.length === 0, `nothing is fetched from outside the server${external.length ? ": " + external.join(" ") : ""}`);
  check(failed.length === 0, `every request of the map succeeds${failed.length ? ": " + failed.join(" ") : ""}`);
  check(errors.length === 0, `no console errors${errors.length ? ": " + errors.join(" | ") : ""}`);
} catch (e) {
  check(false, `exception: ${e.stack || e}`);
} finally {
  if (browser) await browser.close().catch(() => {});
  if (server) server.kill("SIGTERM");
  rmSync(work, { recursive: true, force: true });
  clearTimeout(watchdog);
}
// (the failed checks again last: a CI log keeps only the tail of a failing test's output)
console.log(failures.length ? `FAILED: ${failures.length} check(s): ${failures.join(" | ")}` : "PASSED");
process.exit(failures.length ? 1 : 0);
