// Drives the viewer (GET /) in Debian's headless Chromium through playwright-core:
// the page loads and fills the window, the render size follows the viewport and the device pixel
// ratio within the server's pixel limit, a key press, a mouse drag and a touch drag change the
// picture and the camera in the URL, a click on the minimap moves the camera there, the download
// button saves the view, the URL reproduces the view in a fresh page, and nothing is logged as a
// console error.
// usage: node viewer_test.mjs VOXEL_BINARY MAKE_DATASET_BINARY
import { chromium } from "playwright-core";
import { spawn, execFileSync } from "node:child_process";
import { mkdtempSync, rmSync, mkdirSync, writeFileSync, statSync } from "node:fs";
import { createHash } from "node:crypto";

const [voxel, makeDataset] = process.argv.slice(2);
if (!voxel || !makeDataset) {
  console.error("usage: node viewer_test.mjs VOXEL_BINARY MAKE_DATASET_BINARY");
  process.exit(2);
}
const watchdog = setTimeout(() => { console.error("FAIL: timed out after 90 s"); process.exit(1); }, 90000);

const work = mkdtempSync("/tmp/voxel-viewer-test-");
mkdirSync(`${work}/datasets`);
execFileSync(makeDataset, [`${work}/datasets/hills`]);
// A pixel limit below what a 2x screen of 800 x 600 asks for (1600 x 1200), to see it respected.
// Waits in the render queues long enough for a loaded test machine (ctest -j with builds beside
// it): the viewer's handling of a busy server (503, Retry-After) is not what this test checks,
// and Chromium logs every 503 as a console error.
const kMaxPixels = 1000000;
writeFileSync(`${work}/serve.json`, JSON.stringify({
  limits: { max_pixels: kMaxPixels, queue_wait_ms: 10000 },
  lanes: { interactive: { queue_wait_ms: 10000, deadline_ms: 20000 } },
}));

let server, context, userDataDir, touchDir;
const failures = [];
const check = (ok, what) => { console.log(`${ok ? "ok  " : "FAIL"} ${what}`); if (!ok) failures.push(what); };

function startServer() {
  return new Promise((resolve, reject) => {
    server = spawn(voxel, ["serve", "--config", `${work}/serve.json`, "--bind", "127.0.0.1", "--port", "0",
                           "--datasets", `${work}/datasets`],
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

const picture = (page) => page.evaluate(() => document.getElementById("view").toDataURL("image/png"))
  .then((url) => createHash("sha256").update(url).digest("hex"));
const size = (page) => page.evaluate(() => [document.getElementById("view").width, document.getElementById("view").height]);
const param = (page, k) => Number(new URL(page.url()).searchParams.get(k));
const frames = (page) => page.evaluate(() => Number(document.getElementById("view").dataset.frames || 0));

// The page's start in ms after its navigation started (issue 29): the HTML's arrival, the first
// render request (sent) and its response (resource timing), the first frame drawn.
const timeline = (page) => page.evaluate(() => {
  const nav = performance.getEntriesByType("navigation")[0];
  const renders = performance.getEntriesByType("resource").filter((e) => e.name.includes("/v1/render?"));
  const v = document.getElementById("view").dataset;
  return { html: Math.round(nav.responseEnd), request: Number(v.firstRequestMs),
           response: renders.length ? Math.round(renders[0].responseEnd) : NaN, frame: Number(v.firstFrameMs) };
});
const printTimeline = (t, what) =>
  console.log(`figure: timeline of ${what} (ms after navigation start): HTML ${t.html} -> first render request ` +
              `${t.request} -> its response ${t.response} -> first frame on screen ${t.frame}`);

// Waits until the page has drawn at least `n` frames, shows its rest frame (issue 28: the view at
// the chosen quality, nothing in flight or due) and then stayed idle for a moment.
async function settled(page, n) {
  await page.waitForFunction((n) => Number(document.getElementById("view").dataset.frames || 0) >= n, n, { timeout: 20000 });
  await page.waitForFunction(() => document.getElementById("view").dataset.state === "rest", null, { timeout: 20000 })
    .catch(() => {});
  let last = -1;
  for (let i = 0; i < 50; ++i) {
    const f = await frames(page);
    if (f === last) return f;
    last = f;
    await page.waitForTimeout(150);
  }
  return last;
}

try {
  const port = await startServer();
  userDataDir = mkdtempSync("/tmp/voxel-chromium-");
  context = await chromium.launchPersistentContext(userDataDir, {
    executablePath: "/usr/bin/chromium",
    headless: true,
    args: ["--no-sandbox", "--disable-gpu", "--disable-background-networking"],
  });
  const errors = [];
  const apiDocument = [];  // the viewer's start must not wait for /v1/openapi.json: it asks for none
  context.on("request", (r) => { if (r.url().includes("/v1/openapi.json")) apiDocument.push(r.url()); });
  const watch = (page) => {
    page.on("console", (m) => { if (m.type() === "error") errors.push(m.text()); });
    page.on("pageerror", (e) => errors.push(e.message));
  };
  const page = await context.newPage();
  watch(page);
  await page.setViewportSize({ width: 800, height: 600 });
  const base = `http://127.0.0.1:${port}/`;
  await page.goto(`${base}?dataset=hills&x=150&y=190&alt=150&heading=0&pitch=-20&quality=fast`);
  const f0 = await settled(page, 1);
  check(f0 >= 1, "the page loads and draws a first picture");
  printTimeline(await timeline(page), "a URL with a position (800 x 600)");
  const [w1, h1] = await size(page);
  check(w1 === 800 && h1 === 600, `the view fills an 800 x 600 window at 1x (${w1} x ${h1})`);
  const box0 = await page.locator("#view").boundingBox();
  check(box0.width === 800 && box0.height === 600, "the canvas covers the window");

  // A window resize re-renders at the new size.
  await page.setViewportSize({ width: 640, height: 400 });
  await page.waitForFunction(() => document.getElementById("view").width === 640, null, { timeout: 20000 }).catch(() => {});
  const [w2, h2] = await size(page);
  check(w2 === 640 && h2 === 400, `a resized window is rendered at its new size (${w2} x ${h2})`);
  await page.setViewportSize({ width: 800, height: 600 });
  await settled(page, 1);
  const before = await picture(page);
  const options = await page.$$eval("#dataset option", (os) => os.map((o) => o.value));
  check(options.includes("hills"), "the dataset picker lists the server's datasets");
  check((await page.textContent("#readout")).includes("fps"), "the readout shows fps and latency");

  await page.focus("#view");
  await page.keyboard.down("d");  // turn right
  await page.waitForTimeout(400);
  await page.keyboard.up("d");
  const f1 = await settled(page, f0 + 1);
  const after = await picture(page);
  check(f1 > f0, "a key press requests new frames");
  check(after !== before, "a key press changes the picture");
  const url = new URL(page.url());
  check(Number(url.searchParams.get("heading")) > 0, `the camera in the URL follows (heading=${url.searchParams.get("heading")})`);

  // Mouse drag looks around too.
  const box = await page.locator("#view").boundingBox();
  await page.mouse.move(box.x + box.width / 2, box.y + box.height / 2);
  await page.mouse.down();
  await page.mouse.move(box.x + box.width / 2 + 60, box.y + box.height / 2 + 20, { steps: 5 });
  await page.mouse.up();
  const f2 = await settled(page, f1 + 1);
  check(f2 > f1 && (await picture(page)) !== after, "dragging the mouse changes the view");

  // A touch drag (one finger) looks around as the mouse does.
  touchDir = mkdtempSync("/tmp/voxel-chromium-touch-");
  const touchContext = await chromium.launchPersistentContext(touchDir, {
    executablePath: "/usr/bin/chromium", headless: true, hasTouch: true, isMobile: true,
    viewport: { width: 800, height: 600 }, deviceScaleFactor: 2,
    args: ["--no-sandbox", "--disable-gpu", "--disable-background-networking"],
  });
  try {
    const tp = await touchContext.newPage();
    watch(tp);
    await tp.goto(`${base}?dataset=hills&x=150&y=190&alt=150&heading=0&pitch=-20&quality=fast`);
    await settled(tp, 1);
    const [w3, h3] = await size(tp);
    const inner = await tp.evaluate(() => [window.innerWidth, window.innerHeight, window.devicePixelRatio]);
    check(w3 * h3 <= kMaxPixels && w3 > inner[0] && Math.abs(w3 / h3 - inner[0] / inner[1]) < 0.01,
          `a 2x screen gets more pixels, within the server's limit of ${kMaxPixels} (${w3} x ${h3} for ${inner.join(" x ")})`);
    const tf = await frames(tp);
    const cdp = await touchContext.newCDPSession(tp);
    const point = (x, y) => [{ x, y, id: 1 }];
    await cdp.send("Input.dispatchTouchEvent", { type: "touchStart", touchPoints: point(300, 300) });
    for (let i = 1; i <= 6; ++i) await cdp.send("Input.dispatchTouchEvent", { type: "touchMove", touchPoints: point(300 + 15 * i, 300) });
    await cdp.send("Input.dispatchTouchEvent", { type: "touchEnd", touchPoints: [] });
    await settled(tp, tf + 1);
    check(param(tp, "heading") > 5, `a touch drag turns the camera (heading=${param(tp, "heading")})`);
  } finally {
    await touchContext.close().catch(() => {});
  }

  // A click on the minimap moves the camera there: hills is 300 x 200 cells, its minimap 200 px wide.
  const map = await page.locator("#map").boundingBox();
  const fm = await frames(page);
  await page.mouse.click(map.x + map.width * 0.25, map.y + map.height * 0.5);
  await settled(page, fm + 1);
  const mx = param(page, "x"), my = param(page, "y");
  check(Math.abs(mx - 75) < 2 && Math.abs(my - 100) < 2, `a minimap click moves the camera there (x=${mx}, y=${my}; want 75, 100)`);

  // The download button saves the view shown.
  const [download] = await Promise.all([page.waitForEvent("download", { timeout: 10000 }), page.click("#download")]);
  const saved = await download.path();
  // JPEG is the default (the fastest to encode and fetch); the switch offers PNG for exact pixels.
  const chosen = await page.$eval("#format", (s) => s.value);
  check(chosen === "jpeg", `the viewer fetches JPEG by default (${chosen})`);
  check(download.suggestedFilename().endsWith(".jpg") && statSync(saved).size > 1000,
        `the download button saves the view (${download.suggestedFilename()})`);
  const formats = await page.$$eval("#format option", (os) => os.map((o) => o.value));
  check(formats.includes("png") && formats.includes("jpeg") && !formats.includes("depth"),
        `the format switch lists the server's image formats, PNG among them (${formats})`);

  // The switch to PNG: a view of this size is deflated in parts joined into one stream (on a
  // machine with two CPUs or more), which Chromium must draw like any PNG.
  const pngs = [];
  page.on("response", (r) => {  // (PNG is the API's default: the viewer's URL names no format then)
    if (r.url().includes("/v1/render") && r.status() === 200 && r.headers()["content-type"] === "image/png") pngs.push(r.url());
  });
  const drawn = await frames(page);
  await page.selectOption("#format", "png");
  await settled(page, drawn + 1);
  const [pw, ph] = await size(page);
  check(pngs.length > 0 && pw * ph * 3 >= 1 << 20,
        `the PNG switch fetches and draws PNG views (${pngs.length}) of ${pw}x${ph}, 1 MB of rows or more`);

  // The URL is a shareable view: a fresh page with it shows the same picture.
  const shared = page.url();
  const final = await picture(page);
  const second = await context.newPage();
  watch(second);
  await second.setViewportSize({ width: 800, height: 600 });
  await second.goto(shared);
  await settled(second, 1);
  check((await picture(second)) === final, "the URL reproduces the same view in a fresh page");

  // Issue 28: a drag at 1280 x 720 is drawn with moving frames (fast, within a budget) at the
  // frame rate the budget holds, one request in flight at a time; when the drag stops, the same
  // view follows at `high` (the default) and is what the screen shows.
  const drag = await context.newPage();
  watch(drag);
  // The page's render requests open at once, counted in the page (fetch called to body read or
  // failure): the browser's network events from two processes arrive in no fixed order.
  await drag.addInitScript(() => {
    const fetch0 = window.fetch;
    window.renderRequests = { open: 0, most: 0 };
    window.fetch = (url, ...rest) => {
      if (!String(url).includes("/v1/render?")) return fetch0(url, ...rest);
      const c = window.renderRequests;
      c.most = Math.max(c.most, ++c.open);
      let closed = false;
      const close = () => { if (!closed) { closed = true; --c.open; } };
      return fetch0(url, ...rest).then((res) => {
        for (const read of ["blob", "json"]) {
          const f = res[read].bind(res);
          res[read] = () => f().finally(close);
        }
        return res;
      }, (e) => { close(); throw e; });
    };
  });
  await drag.setViewportSize({ width: 1280, height: 720 });
  await drag.goto(`${base}?dataset=hills&x=150&y=190&alt=150&heading=0&pitch=-20`);
  await settled(drag, 1);
  const sent = [];
  let aborted = 0;
  drag.on("request", (r) => { if (r.url().includes("/v1/render?")) sent.push(new URL(r.url())); });
  drag.on("requestfailed", (r) => { if (r.url().includes("/v1/render?")) ++aborted; });
  const tolerances = [];
  drag.on("response", (r) => {
    if (r.url().includes("budget_ms=")) tolerances.push(Number(r.headers()["x-voxel-tolerance"]));
  });
  await drag.mouse.move(640, 360);
  await drag.mouse.down();
  const dragStart = Date.now(), framesBefore = await frames(drag);
  for (let i = 0; Date.now() - dragStart < 3000; ++i) {
    await drag.mouse.move(640 + 200 * Math.sin(i / 15), 360 + 40 * Math.sin(i / 40));
    await drag.waitForTimeout(8);
  }
  const dragMs = Date.now() - dragStart, drawnInDrag = (await frames(drag)) - framesBefore;
  await drag.mouse.up();
  const fps = drawnInDrag / (dragMs / 1000);
  const moving = sent.filter((u) => u.searchParams.has("budget_ms"));
  const budgets = moving.map((u) => Number(u.searchParams.get("budget_ms")));
  console.log(`figure: ${fps.toFixed(1)} frames a second shown while dragging at 1280 x 720 (${drawnInDrag} in ` +
              `${dragMs} ms; budget_ms ${Math.min(...budgets)}..${Math.max(...budgets)}, tolerance ` +
              `${Math.min(...tolerances).toFixed(2)}..${Math.max(...tolerances).toFixed(2)} px; ${aborted} rest frame(s) aborted)`);
  // Generous: the machine running the tests is loaded (the figure above is measured quietly); 4.9
  // to 6.8 were measured at load averages 12 to 31 on 2 cores, a viewer that stalls shows ~0.
  check(fps > 2, `the view follows a drag at more than 2 frames a second (${fps.toFixed(1)})`);
  check(moving.length > 0 && moving.every((u) => u.searchParams.get("quality") === "fast" &&
                                                 u.searchParams.get("width") === "1280" && u.searchParams.get("height") === "720"),
        `moving frames are fast at the window's size within a budget (${moving.length})`);
  await settled(drag, 1);
  const most = await drag.evaluate(() => window.renderRequests.most);
  check(most === 1, `never more than one render request in flight (${most})`);
  const last = sent[sent.length - 1], lastMoving = moving[moving.length - 1];
  const pose = (u) => ["dataset", "x", "y", "alt", "heading", "pitch", "fov", "distance", "width", "height"]
    .map((k) => u.searchParams.get(k)).join(",");
  const pageUrl = new URL(drag.url());
  check(last && last.searchParams.get("quality") === "high" && !last.searchParams.has("budget_ms") &&
        lastMoving && pose(last) === pose(lastMoving) &&
        ["x", "y", "alt", "heading", "pitch"].every((k) => last.searchParams.get(k) === pageUrl.searchParams.get(k)),
        `after the drag, the same view at high (${last ? last.search : "none"} after ${lastMoving ? lastMoving.search : "none"})`);
  // The picture on screen is that response: the same URL fetched and decoded again, pixel for pixel.
  const onScreen = await drag.evaluate(async (want) => {
    const view = document.getElementById("view");
    if (!view.dataset.request || !want.endsWith(view.dataset.request)) return "the view shows " + view.dataset.request;
    const bitmap = await createImageBitmap(await (await fetch(view.dataset.request)).blob());
    const c = document.createElement("canvas");
    c.width = bitmap.width; c.height = bitmap.height;
    c.getContext("2d").drawImage(bitmap, 0, 0);
    return c.toDataURL("image/png") === view.toDataURL("image/png") ? "same" : "different pixels";
  }, last ? last.href : "");
  check(onScreen === "same", `the screen shows the high frame (${onScreen})`);
  const readout = await drag.textContent("#readout");
  check(/high/.test(readout) && /(tolerance [0-9.]+ px|own steps)/.test(readout),
        `the readout shows the quality and tolerance of the frame on screen (${readout.split("\n")[0]})`);
  await drag.close();

  // A page without a camera starts from the dataset's suggested camera (issue 29: the CLI, HTTP and
  // the viewer share one default), and says when its first frame was on screen (ms after the
  // navigation started; a figure for the note, not asserted: wall-clock bounds are for benchmarks).
  const plain = await context.newPage();
  watch(plain);
  await plain.setViewportSize({ width: 800, height: 600 });
  const renders = [];
  plain.on("request", (r) => { if (r.url().includes("/v1/render?")) renders.push(new URL(r.url())); });
  await plain.goto(`${base}?dataset=hills`);
  await settled(plain, 1);
  const suggested = (await (await fetch(`${base}v1/datasets/hills`)).json()).suggested_camera;
  const first = renders[0];
  const near = (k, tol) => first && Math.abs(Number(first.searchParams.get(k)) - suggested[k]) <= tol;
  check(suggested && near("x", 1e-3) && near("y", 1e-3) && near("alt", 1e-2) && near("heading", 1e-2) &&
        near("pitch", 1e-2),
        `the first view without a camera is the suggested camera (${first ? first.search : "no request"} vs ${JSON.stringify(suggested)})`);
  // The first frame is small and fast (a quarter of each side), the full one follows.
  const full = renders.find((u) => u.searchParams.get("width") === "800");
  check(first && first.searchParams.get("quality") === "fast" && first.searchParams.get("width") === "200" &&
        first.searchParams.get("height") === "150" && full && full.searchParams.get("height") === "600",
        `a small fast first frame, then the full one (${renders.map((u) => `${u.searchParams.get("width")}x${u.searchParams.get("height")} ${u.searchParams.get("quality")}`).join(", ")})`);
  const t = await timeline(plain);
  printTimeline(t, "a URL with only the dataset (800 x 600)");
  console.log(`figure: first frame on screen ${t.frame} ms after navigation (800 x 600, ${first ? first.searchParams.get("quality") : "?"})`);
  check(apiDocument.length === 0, `the viewer does not fetch the API document (${apiDocument.length})`);

  // GET /docs renders the API document with the vendored Redoc (no internet on these machines).
  const docs = await context.newPage();
  watch(docs);
  const external = [];
  docs.on("request", (r) => { if (!r.url().startsWith(base) && !r.url().startsWith("blob:") && !r.url().startsWith("data:")) external.push(r.url()); });
  await docs.goto(`${base}docs`);
  const rendered = await docs.waitForFunction(() => document.body.innerText.includes("Render one view"), null, { timeout: 30000 })
    .then(() => true, () => false);
  check(rendered, "GET /docs renders the API document (Redoc)");
  check(external.length === 0, `GET /docs fetches nothing from outside the server${external.length ? ": " + external.join(" ") : ""}`);

  check(errors.length === 0, `no console errors${errors.length ? ": " + errors.join(" | ") : ""}`);
} catch (e) {
  check(false, `exception: ${e.stack || e}`);
} finally {
  if (context) await context.close().catch(() => {});
  if (server) server.kill("SIGTERM");
  rmSync(work, { recursive: true, force: true });
  if (userDataDir) rmSync(userDataDir, { recursive: true, force: true });
  if (touchDir) rmSync(touchDir, { recursive: true, force: true });
  clearTimeout(watchdog);
}
// (the failed checks again last: a CI log keeps only the tail of a failing test's output)
console.log(failures.length ? `FAILED: ${failures.length} check(s): ${failures.join(" | ")}` : "PASSED");
process.exit(failures.length ? 1 : 0);
