// Drives the viewer (GET /) in Debian's headless Chromium through playwright-core:
// the page loads and shows a picture, a key press changes the picture and the camera in the URL,
// the URL reproduces the view in a fresh page, and nothing is logged as a console error.
// usage: node viewer_test.mjs VOXEL_BINARY MAKE_DATASET_BINARY
import { chromium } from "playwright-core";
import { spawn, execFileSync } from "node:child_process";
import { mkdtempSync, rmSync, mkdirSync } from "node:fs";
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

let server, context, userDataDir;
const failures = [];
const check = (ok, what) => { console.log(`${ok ? "ok  " : "FAIL"} ${what}`); if (!ok) failures.push(what); };

function startServer() {
  return new Promise((resolve, reject) => {
    server = spawn(voxel, ["serve", "--bind", "127.0.0.1", "--port", "0", "--datasets", `${work}/datasets`],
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
const frames = (page) => page.evaluate(() => Number(document.getElementById("view").dataset.frames || 0));

// Waits until the page has drawn at least `n` frames and then stayed idle for a moment.
async function settled(page, n) {
  await page.waitForFunction((n) => Number(document.getElementById("view").dataset.frames || 0) >= n, n, { timeout: 20000 });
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
  const watch = (page) => {
    page.on("console", (m) => { if (m.type() === "error") errors.push(m.text()); });
    page.on("pageerror", (e) => errors.push(e.message));
  };
  const page = await context.newPage();
  watch(page);
  const base = `http://127.0.0.1:${port}/`;
  await page.goto(`${base}?dataset=hills&x=150&y=190&alt=150&heading=0&pitch=-20&quality=fast`);
  const f0 = await settled(page, 1);
  check(f0 >= 1, "the page loads and draws a first picture");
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

  // The URL is a shareable view: a fresh page with it shows the same picture.
  const shared = page.url();
  const final = await picture(page);
  const second = await context.newPage();
  watch(second);
  await second.goto(shared);
  await settled(second, 1);
  check((await picture(second)) === final, "the URL reproduces the same view in a fresh page");

  check(errors.length === 0, `no console errors${errors.length ? ": " + errors.join(" | ") : ""}`);
} catch (e) {
  check(false, `exception: ${e.stack || e}`);
} finally {
  if (context) await context.close().catch(() => {});
  if (server) server.kill("SIGTERM");
  rmSync(work, { recursive: true, force: true });
  if (userDataDir) rmSync(userDataDir, { recursive: true, force: true });
  clearTimeout(watchdog);
}
console.log(failures.length ? `FAILED: ${failures.length} check(s)` : "PASSED");
process.exit(failures.length ? 1 : 0);
